// The bytes of an input file, mapped (regular files) or read whole (pipes),
// and the buffer its points are parsed into.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail {

// A file's whole content, read-only, valid while the object lives. Throws
// IoError naming the path when it cannot be opened or read.
class FileData {
public:
    explicit FileData(const std::string& path);
    ~FileData();
    FileData(const FileData&) = delete;
    FileData& operator=(const FileData&) = delete;

    std::string_view bytes() const { return view_; }

private:
    void* map_ = nullptr;  // the mapping, when the file could be mapped
    std::size_t map_size_ = 0;
    std::string copy_;  // the content read with read(2) otherwise
    std::string_view view_;
};

// A vector of n points, under transparent huge pages where it spans whole
// 2 MiB pages: touching a large buffer 4 KiB at a time costs a good part of a parse.
std::vector<Point> point_buffer(std::size_t n);

}  // namespace peel::io::detail
