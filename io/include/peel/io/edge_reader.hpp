// Reader for edge lists: the .edges files peel and `peel generate` write.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io {

// Parses "i j" lines (two 0-based point ids, separated by spaces, tabs, a
// comma or a semicolon; LF, CRLF or CR line ends). Blank lines and text after
// '#' are skipped. Ids must be < point_count and differ. Edges come back as
// read (a < b), repeats included. Throws IoError naming `name` and the line.
std::vector<Edge> parse_edge_list(std::string_view data, const std::string& name, std::size_t point_count);

// Reads an edge list file; see parse_edge_list. Throws IoError.
std::vector<Edge> read_edge_list(const std::string& path, std::size_t point_count);

}  // namespace peel::io
