// The vertex records of a binary PLY file whose elements all have one record
// size, for the chunked reader (other PLY files are read whole).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail {

// Where the vertex records start, their size, and where x and y sit in one.
struct PlyRecords {
    std::size_t offset = 0;
    std::size_t stride = 0;
    std::uint64_t count = 0;
    std::size_t x = 0, y = 0;              // byte offsets within a record
    unsigned char x_type = 0, y_type = 0;  // the reader's scalar type codes
    bool big = false;
    // The truncation error of an element after the vertices (empty: none),
    // which the whole-file reader reports once the vertices are read.
    std::string trailing_error;
    std::uint64_t trailing_record = 0;
};

// The vertex records from the file's first bytes and its size; nothing for an
// ascii body, a header longer than head, or a list property in any element.
// Throws IoError as the whole-file reader does (header, truncation before or in the vertices).
std::optional<PlyRecords> ply_fixed_records(std::string_view head, std::uint64_t file_size, const std::string& name);

// Converts count vertex records stored at base, the first being record
// first_record (from 0). Throws IoError naming a vertex that is not finite.
std::vector<Point> ply_records(const char* base, std::size_t count, const PlyRecords& records, const std::string& name,
                               std::uint64_t first_record);

}  // namespace peel::io::detail
