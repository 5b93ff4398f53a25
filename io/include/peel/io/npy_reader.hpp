// Reader for NumPy .npy arrays of points: shape (N, 2) or (N, 3), float32 or float64.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io {

// Parses .npy data (x, y from the first two columns); name is used in error messages. Throws IoError.
std::vector<Point> parse_npy_points(std::string_view data, const std::string& name);

// Reads a .npy file. Throws IoError naming the file (and record).
std::vector<Point> read_npy_points(const std::string& path);

}  // namespace peel::io
