// Reader for PLY files (ascii, binary little and big endian): x, y of the vertex element.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io {

// Parses PLY data; name is used in error messages. Throws IoError.
std::vector<Point> parse_ply_points(std::string_view data, const std::string& name);

// Reads a PLY file. Throws IoError naming the file (and vertex).
std::vector<Point> read_ply_points(const std::string& path);

}  // namespace peel::io
