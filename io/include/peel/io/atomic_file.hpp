// An output file that appears only when complete: write to a temporary, then rename;
// or, for a pipe, a device or standard output, written through without a rename.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

namespace peel::io {

// Identity of a regular file: its device and inode.
struct FileId {
    std::uint64_t device = 0;
    std::uint64_t inode = 0;
    bool operator==(const FileId&) const = default;
};

// The regular file an input path reads ("-" is standard input), if it is one.
std::optional<FileId> input_file_id(const std::string& path);

// The regular file an output path would write through or replace, if one exists yet.
std::optional<FileId> output_file_id(const std::string& path);

// True when two output paths write one file: the same existing file, or
// the same new one (their final targets, made absolute, are equal).
bool same_output(const std::string& a, const std::string& b);

// Fails early, with the IoError writing would give, when path cannot be
// written; creates nothing, and opens no FIFO or device (a FIFO's reader
// would see an end of file).
void check_output(const std::string& path);

// Buffered writer to a temporary in path's folder; commit() flushes, checks
// for errors (disk full included) and renames onto path. If it is destroyed
// without commit(), the temporary is removed and path is untouched.
//
// A path that resolves to a symlink's target replaces that target in its own
// folder and the link stays; one that names a descriptor ("-",
// /dev/stdout, /dev/fd/N), a FIFO, a device or a socket is written through as the bytes come, with no rename:
// a reader there sees the bytes of a failed run up to the failure, and the
// exit status tells. A writer that rewrites its first bytes last (rewrites:
// the PLY header) spools a direct output to an unnamed file in spool_dir
// (TMPDIR, else /tmp, when empty) and copies it through on commit.
//
// The temporary is an unnamed O_TMPFILE file where the filesystem supports
// it, so a killed process leaves nothing behind: commit() links it as
// "<path>.peel-tmp-XXXXXX" just before the rename. Elsewhere it is that named
// file from the start (mkstemp); a process killed while writing leaves it,
// and a later commit to the same path removes such temporaries once they are
// an hour old.
class AtomicFile {
public:
    // Throws IoError when the output cannot be created (folder not writable, a folder at path).
    explicit AtomicFile(std::string path, bool rewrites = false, const std::string& spool_dir = {});
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Appends raw bytes.
    void write(std::string_view bytes);
    // Appends a double in shortest round-trip form.
    void write_number(double value);
    // Appends an unsigned integer.
    void write_number(unsigned long long value);
    // Replaces bytes already written, from offset on (a header whose counts come
    // last). Flushes first; throws IoError on failure, std::out_of_range past the end.
    void overwrite(std::uint64_t offset, std::string_view bytes);
    // Flushes and fsyncs the temporary (the fsync of commit() then finds little to write). Throws IoError.
    void sync();
    // Flushes, fsyncs and renames onto the final path. Throws IoError on failure.
    void commit();

    const std::string& path() const { return path_; }

    // True while the temporary has no name (O_TMPFILE).
    bool unnamed() const { return tmp_path_.empty(); }

    // True when the output is written through (a pipe, a device, standard output), not renamed.
    bool direct() const { return direct_fd_ >= 0; }

private:
    void open_replacement(const std::string& target);
    void open_direct(int fd, bool rewrites, const std::string& spool_dir);
    void commit_direct();
    void flush_buffer();
    void start_writeback();
    int open_named();
    void link_temporary();
    std::string path_;    // as given: what messages name
    std::string target_;  // the file replaced on commit (a symlink's final target)
    std::string tmp_path_;
    int direct_fd_ = -1;  // the written-through output; file_ is then it or the spool
    bool spooled_ = false;  // file_ is a spool, copied to direct_fd_ on commit
    std::FILE* file_ = nullptr;
    std::string buffer_;
    std::uint64_t size_ = 0;  // bytes written so far, buffered ones included
    std::uint64_t writeback_started_ = 0;  // bytes the system was told to write to disk
    bool committed_ = false;
};

}  // namespace peel::io
