// Reader for delimited text point files (x y per line).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io {

// Parses text point data; name is used in error messages. Throws IoError.
std::vector<Point> parse_text_points(std::string_view data, const std::string& name);

// Reads a text point file. Throws IoError naming the file (and line).
std::vector<Point> read_text_points(const std::string& path);

}  // namespace peel::io
