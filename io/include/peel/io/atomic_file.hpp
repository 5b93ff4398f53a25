// An output file that appears only when complete: write to a temporary, then rename.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace peel::io {

// Buffered writer to a temporary in path's folder; commit() flushes, checks
// for errors (disk full included) and renames onto path. If it is destroyed
// without commit(), the temporary is removed and path is untouched.
//
// The temporary is an unnamed O_TMPFILE file where the filesystem supports
// it, so a killed process leaves nothing behind: commit() links it as
// "<path>.peel-tmp-XXXXXX" just before the rename. Elsewhere it is that named
// file from the start (mkstemp); a process killed while writing leaves it,
// and a later commit to the same path removes such temporaries once they are
// an hour old.
class AtomicFile {
public:
    explicit AtomicFile(std::string path);  // throws IoError when the folder is not writable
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

private:
    void flush_buffer();
    void start_writeback();
    int open_named();
    void link_temporary();
    std::string path_;
    std::string tmp_path_;
    std::FILE* file_ = nullptr;
    std::string buffer_;
    std::uint64_t size_ = 0;  // bytes written so far, buffered ones included
    std::uint64_t writeback_started_ = 0;  // bytes the system was told to write to disk
    bool committed_ = false;
};

}  // namespace peel::io
