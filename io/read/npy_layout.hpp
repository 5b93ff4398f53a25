// The layout of a .npy file, for the whole-file and the chunked reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail {

// Where an NPY file's rows start and how they are stored.
struct NpyLayout {
    std::size_t data_offset = 0;
    std::uint64_t rows = 0;
    std::size_t cols = 2;
    std::size_t value_size = 8;
    bool big = false;
    std::string descr;

    std::size_t row_bytes() const { return cols * value_size; }
};

// Reads the layout from the file's first bytes (holding the whole header). Throws IoError.
NpyLayout npy_layout(std::string_view head, const std::string& name);

// Converts count rows stored at base, the first being row first_row of the file. Throws IoError.
std::vector<Point> npy_rows(const char* base, std::size_t count, const NpyLayout& layout, const std::string& name,
                            std::uint64_t first_row);

// The message for a file holding fewer rows than its header says.
std::string npy_truncated(const NpyLayout& layout, std::uint64_t rows_held);

}  // namespace peel::io::detail
