// The bytes of an input file, read whole, and the buffer its points are parsed into.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail {

// An open read-only file, closed on scope exit. Throws IoError naming the path.
class FileHandle {
public:
    explicit FileHandle(const std::string& path);
    ~FileHandle();
    FileHandle(const FileHandle&) = delete;
    FileHandle& operator=(const FileHandle&) = delete;

    int fd() const { return fd_; }
    // Reads up to bytes at offset; returns how many (fewer only at the end of the file).
    std::size_t read_at(std::uint64_t offset, char* out, std::size_t bytes) const;

private:
    std::string path_;
    int fd_;
};

// Size of a regular file in bytes; 0 for anything else (pipes, folders) or on error.
std::uint64_t regular_file_size(const std::string& path);

// A file's whole content, read-only, valid while the object lives. Throws
// IoError naming the path when it cannot be opened or read.
// read(2) rather than mmap: a mapped file that another process truncates
// raises SIGBUS on the lost pages, while read(2) just returns fewer bytes,
// which parse as a shorter file or fail cleanly (tests/test_faults.cpp).
class FileData {
public:
    explicit FileData(const std::string& path);

    std::string_view bytes() const { return {data_.get(), size_}; }

private:
    // Moves the bytes read so far into a buffer of at least the given capacity.
    void grow(std::size_t capacity);
    // Reads the first bytes (at most the capacity) of a large file in parallel pieces; returns how many.
    std::size_t read_in_parallel(const FileHandle& file, std::size_t bytes);

    std::unique_ptr<char[]> data_;
    std::size_t size_ = 0;
    std::size_t capacity_ = 0;
};

// A vector of n points, under transparent huge pages where it spans whole
// 2 MiB pages: touching a large buffer 4 KiB at a time costs a good part of a parse.
std::vector<Point> point_buffer(std::size_t n);

}  // namespace peel::io::detail
