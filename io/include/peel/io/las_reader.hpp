// Reader for ASPRS LAS 1.0-1.4 point clouds (point data formats 0-10); LAZ is refused.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io {

// Parses LAS data (scaled and offset x, y; z ignored); name is used in messages. Throws IoError.
std::vector<Point> parse_las_points(std::string_view data, const std::string& name);

// Reads a LAS file. Throws IoError naming the file (and record).
std::vector<Point> read_las_points(const std::string& path);

}  // namespace peel::io
