// The layout of a LAS file's point records, for the whole-file and the chunked reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail {

// Where a LAS file's point records start, how long each is, and how X and Y map to coordinates.
struct LasLayout {
    unsigned version_minor = 0;
    unsigned format = 0;
    std::size_t offset = 0;
    std::size_t stride = 0;
    std::uint64_t count = 0;
    double scale[2] = {1, 1};
    double shift[2] = {0, 0};
};

// Reads and checks the public header from the file's first bytes (the header
// and the variable length records, or as many of them as head holds), refusing
// LAZ. Throws IoError.
LasLayout las_layout(std::string_view head, const std::string& name);

// Converts count records stored at base, the first being record first_record
// (from 0) of the file. Throws IoError naming a record whose point is not finite.
std::vector<Point> las_records(const char* base, std::size_t count, const LasLayout& layout, const std::string& name,
                               std::uint64_t first_record);

// The message for a file holding fewer records than its header says.
std::string las_truncated(const LasLayout& layout, std::uint64_t records_held);

}  // namespace peel::io::detail
