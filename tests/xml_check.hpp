// A small XML checker for the tests (balanced tags, quoted unique attributes,
// one root), and checks of the SVG the writer produces.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "peel/types.hpp"

namespace peel::testing {

// One element: its name and attributes.
struct XmlElement {
    std::string name;
    std::map<std::string, std::string> attrs;
};

// A parsed document: its elements, how many of each name, its text.
struct XmlDoc {
    std::vector<XmlElement> elements;  // in document order
    std::map<std::string, std::size_t> counts;
    std::string texts;  // all character data, concatenated
};

// Parses the (entity-free) XML the SVG writer produces, checking that it is
// well-formed; throws std::runtime_error when it is not.
XmlDoc parse_xml(const std::string& s);

// Every number in an attribute value (path data, point lists, lengths).
std::vector<double> numbers_in(const std::string& value);

// Reads and checks an SVG file: well-formed, 1000 wide, all numbers finite and on the canvas.
XmlDoc check_svg(const std::string& path);

// The (x, y) pixel pairs of the first element named name.
std::vector<Point> pixel_points(const XmlDoc& doc, const std::string& name);

}  // namespace peel::testing
