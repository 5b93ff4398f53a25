// An output file that appears only when complete: write to a temporary, then rename.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace peel::io {

// Buffered writer to "<path>.peel-tmp-XXXXXX" beside path; commit() flushes,
// checks for errors (disk full included) and renames onto path. If it is
// destroyed without commit(), the temporary is removed and path is untouched.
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
    // Flushes, fsyncs and renames onto the final path. Throws IoError on failure.
    void commit();

    const std::string& path() const { return path_; }

private:
    void flush_buffer();
    std::string path_;
    std::string tmp_path_;
    std::FILE* file_ = nullptr;
    std::string buffer_;
    bool committed_ = false;
};

}  // namespace peel::io
