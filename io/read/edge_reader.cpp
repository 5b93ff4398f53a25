// Reader for edge lists ("i j" per line).
#include "peel/io/edge_reader.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "peel/io/error.hpp"

namespace peel::io {
namespace {

// True for the characters that separate the two ids.
bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';'; }

// The fields of one line (comment removed).
std::vector<std::string_view> fields_of(std::string_view line) {
    line = line.substr(0, line.find('#'));
    std::vector<std::string_view> fields;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && is_separator(line[i])) ++i;
        std::size_t j = i;
        while (j < line.size() && !is_separator(line[j])) ++j;
        if (j > i) fields.push_back(line.substr(i, j - i));
        i = j;
    }
    return fields;
}

// One id field, checked against the point count.
PointId parse_id(std::string_view field, const std::string& name, std::size_t line, std::size_t point_count) {
    unsigned long long v = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == field.data() + field.size() && v >= point_count))
        throw IoError(name, line, "point id " + std::string(field) + " out of range (the point file has " +
                                      std::to_string(point_count) + " points)");
    if (ec != std::errc() || end != field.data() + field.size())
        throw IoError(name, line, "expected a point id (a non-negative integer), got \"" +
                                      std::string(field.substr(0, 40)) + "\"");
    return static_cast<PointId>(v);
}

// Parses one non-blank line into an edge.
Edge parse_line(std::string_view text, const std::string& name, std::size_t line, std::size_t point_count) {
    const auto fields = fields_of(text);
    if (fields.size() != 2)
        throw IoError(name, line, "expected two point ids \"i j\", got " + std::to_string(fields.size()) + " fields");
    const PointId a = parse_id(fields[0], name, line, point_count);
    const PointId b = parse_id(fields[1], name, line, point_count);
    if (a == b) throw IoError(name, line, "edge from point " + std::to_string(a) + " to itself");
    return make_edge(a, b);
}

}  // namespace

std::vector<Edge> parse_edge_list(std::string_view data, const std::string& name, std::size_t point_count) {
    std::vector<Edge> edges;
    std::size_t line = 0, pos = 0;
    while (pos < data.size()) {
        std::size_t end = data.find_first_of("\r\n", pos);
        if (end == std::string_view::npos) end = data.size();
        ++line;
        const std::string_view text = data.substr(pos, end - pos);
        if (!fields_of(text).empty()) edges.push_back(parse_line(text, name, line, point_count));
        pos = end + (data.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    }
    return edges;
}

std::vector<Edge> read_edge_list(const std::string& path, std::size_t point_count) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path, 0, std::string("cannot open: ") + std::strerror(errno));
    std::ostringstream data;
    data << in.rdbuf();
    if (in.bad()) throw IoError(path, 0, "cannot read");
    return parse_edge_list(data.str(), path, point_count);
}

}  // namespace peel::io
