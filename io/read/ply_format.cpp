// The PLY grammar both PLY readers share: header parsing, scalar loads, the
// truncation message and the walk over ascii record lines.
#include "read/ply_format.hpp"

#include <fast_float/fast_float.h>

#include <array>
#include <charconv>
#include <cmath>

#include "peel/io/error.hpp"
#include "read/binary.hpp"

namespace peel::io::detail::ply {
namespace {

// Every scalar type name of the PLY header, both spellings.
constexpr std::array<std::pair<std::string_view, Scalar>, 16> kScalarNames{{
    {"char", Scalar::int8},     {"int8", Scalar::int8},       {"uchar", Scalar::uint8},
    {"uint8", Scalar::uint8},   {"short", Scalar::int16},     {"int16", Scalar::int16},
    {"ushort", Scalar::uint16}, {"uint16", Scalar::uint16},   {"int", Scalar::int32},
    {"int32", Scalar::int32},   {"uint", Scalar::uint32},     {"uint32", Scalar::uint32},
    {"float", Scalar::float32}, {"float32", Scalar::float32}, {"double", Scalar::float64},
    {"float64", Scalar::float64},
}};

// Splits a line into blank-separated words.
std::vector<std::string_view> words_of(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (true) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        if (i == line.size()) return words;
        const std::size_t begin = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        words.push_back(line.substr(begin, i - begin));
    }
}

// Parses the header line by line; errors name the header line.
class HeaderParser {
public:
    HeaderParser(std::string_view data, const std::string& name) : data_(data), name_(name) {}

    // Reads the header through end_header.
    Header parse() {
        std::string_view line;
        if (!next(line) || line != "ply") fail("not a PLY file: the first line is not \"ply\"");
        bool format_seen = false;
        while (true) {
            if (!next(line)) fail("PLY header: no end_header line");
            const auto w = words_of(line);
            if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
            if (w[0] == "end_header") break;
            if (w[0] == "format") {
                format_seen = true;
                h_.encoding = encoding(w);
            } else if (w[0] == "element") {
                h_.elements.push_back(element(w));
            } else if (w[0] == "property") {
                property(w);
            } else {
                fail("PLY header: unexpected line \"" + std::string(line) + "\"");
            }
        }
        if (!format_seen) fail("PLY header: no format line");
        h_.body = pos_;
        h_.body_line = line_;
        return h_;
    }

private:
    // Throws a header error on the current line.
    [[noreturn]] void fail(const std::string& message) { throw IoError(name_, line_, message); }

    // The next line without its LF (or CRLF); false at the end of the data.
    bool next(std::string_view& line) {
        if (pos_ >= data_.size()) return false;
        const std::size_t end = data_.find('\n', pos_);
        if (end == std::string_view::npos) return false;  // a header line always ends in LF
        line = data_.substr(pos_, end - pos_);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos_ = end + 1;
        ++line_;
        return true;
    }
    // The encoding of a "format" line.
    Encoding encoding(const std::vector<std::string_view>& w) {
        if (w.size() != 3 || w[2] != "1.0") fail("PLY header: expected \"format <encoding> 1.0\"");
        if (w[1] == "ascii") return Encoding::ascii;
        if (w[1] == "binary_little_endian") return Encoding::little;
        if (w[1] == "binary_big_endian") return Encoding::big;
        fail("PLY header: unknown format \"" + std::string(w[1]) + "\"");
    }
    // The element an "element" line opens.
    Element element(const std::vector<std::string_view>& w) {
        std::uint64_t count = 0;
        if (w.size() != 3) fail("PLY header: expected \"element <name> <count>\"");
        const auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), count);
        if (ec != std::errc() || end != w[2].data() + w[2].size())
            fail("PLY header: element count is not a number: \"" + std::string(w[2]) + "\"");
        return Element{std::string(w[1]), count, {}};
    }
    // The scalar type a type name stands for.
    Scalar scalar(std::string_view word) {
        for (const auto& [text, type] : kScalarNames)
            if (word == text) return type;
        fail("PLY header: unknown property type \"" + std::string(word) + "\"");
    }
    // Adds the property of a "property" line to the last element.
    void property(const std::vector<std::string_view>& w) {
        if (h_.elements.empty()) fail("PLY header: property before any element");
        Property p;
        if (w.size() == 5 && w[1] == "list") {
            p = Property{std::string(w[4]), scalar(w[3]), true, scalar(w[2])};
            if (p.count_type == Scalar::float32 || p.count_type == Scalar::float64)
                fail("PLY header: a list count must have an integer type");
        } else if (w.size() == 3) {
            p = Property{std::string(w[2]), scalar(w[1])};
        } else {
            fail("PLY header: expected \"property <type> <name>\" or \"property list <type> <type> <name>\"");
        }
        h_.elements.back().props.push_back(std::move(p));
    }

    std::string_view data_;
    const std::string& name_;
    std::size_t pos_ = 0;
    std::size_t line_ = 0;
    Header h_;
};

}  // namespace

// Bytes of a scalar type.
std::size_t size_of(Scalar t) {
    constexpr std::array<std::size_t, 8> sizes{1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[static_cast<std::size_t>(t)];
}

// Adds up the property sizes; none once a list comes.
std::optional<std::size_t> Element::fixed_size() const {
    std::size_t size = 0;
    for (const Property& p : props) {
        if (p.list) return std::nullopt;
        size += size_of(p.type);
    }
    return size;
}

// Runs the line-by-line header parser.
Header parse_header(std::string_view data, const std::string& name) { return HeaderParser(data, name).parse(); }

// Offset of property k within a record of e, which holds no list before it.
std::size_t fixed_offset_of(const Element& e, std::size_t k) {
    std::size_t off = 0;
    for (std::size_t i = 0; i < k; ++i) off += size_of(e.props[i].type);
    return off;
}

// "face 7: the file is truncated (the header says 9 face records)".
std::string truncated_message(const Element& e, std::uint64_t record) {
    return e.name + " " + std::to_string(record) + ": the file is truncated (the header says " +
           std::to_string(e.count) + " " + e.name + " records)";
}

// Finds the vertex element and its x and y properties.
VertexColumns vertex_columns(const Header& h, const std::string& name) {
    for (std::size_t e = 0; e < h.elements.size(); ++e) {
        if (h.elements[e].name != "vertex") continue;
        const auto& props = h.elements[e].props;
        const auto find = [&](std::string_view axis) {
            for (std::size_t i = 0; i < props.size(); ++i) {
                if (props[i].name != axis) continue;
                if (props[i].list) throw IoError(name, 0, "PLY vertex property " + std::string(axis) + " is a list");
                return i;
            }
            throw IoError(name, 0, "PLY vertex element has no " + std::string(axis) + " property");
        };
        return {e, find("x"), find("y")};
    }
    throw IoError(name, 0, "PLY header has no vertex element");
}

// Loads a binary scalar of type t at p as a double.
double load_scalar(const char* p, Scalar t, bool big) {
    switch (t) {
        case Scalar::int8: return static_cast<signed char>(*p);
        case Scalar::uint8: return static_cast<unsigned char>(*p);
        case Scalar::int16: return load<std::int16_t>(p, big);
        case Scalar::uint16: return load<std::uint16_t>(p, big);
        case Scalar::int32: return load<std::int32_t>(p, big);
        case Scalar::uint32: return load<std::uint32_t>(p, big);
        case Scalar::float32: return load<float>(p, big);
        case Scalar::float64: return load<double>(p, big);
    }
    return 0.0;
}

AsciiBody::AsciiBody(std::string_view data, const Header& h, const std::string& name)
    : data_(data), pos_(h.body), line_(h.body_line), name_(name) {}

AsciiBody::AsciiBody(std::string_view data, std::size_t pos, std::size_t line, const std::string& name)
    : data_(data), pos_(pos), line_(line), name_(name) {}

// One line per record; too few lines is a truncation.
void AsciiBody::skip(const Element& e) {
    std::string_view line;
    for (std::uint64_t r = 0; r < e.count; ++r)
        if (!next(line)) truncated(e, r + 1);
}

// Element by element, record by record, until the data or the elements end.
void AsciiBody::walk(const Header& h, const VertexColumns& c, std::size_t& element, std::uint64_t& record,
                     std::vector<Point>& out) {
    std::string_view line;
    while (element < h.elements.size()) {
        const Element& e = h.elements[element];
        if (record == e.count) {
            ++element;
            record = 0;
            continue;
        }
        if (!next(line)) return;
        ++record;
        if (element == c.element) out.push_back(vertex(e, c, line, record));
    }
}

// Moves the walk to another place of the data.
void AsciiBody::resume_at(std::size_t pos, std::size_t line) {
    pos_ = pos;
    line_ = line;
}

// The error names the vertex and the line it is on.
void AsciiBody::fail(std::uint64_t record, const std::string& what) {
    throw IoError(name_, line_, "vertex " + std::to_string(record) + ": " + what);
}

// The error names the line after the last one read.
void AsciiBody::truncated(const Element& e, std::uint64_t record) {
    throw IoError(name_, line_ + 1, truncated_message(e, record));
}

// Blank lines are stepped over (and counted).
bool AsciiBody::next(std::string_view& line) {
    while (pos_ < data_.size()) {
        std::size_t end = data_.find('\n', pos_);
        if (end == std::string_view::npos) end = data_.size();
        line = data_.substr(pos_, end - pos_);
        pos_ = end + 1;
        ++line_;
        if (line.find_first_not_of(" \t\r") != std::string_view::npos) return true;
    }
    return false;
}

// The whole word must be a number; an out-of-range one reads as its limit.
double AsciiBody::number(std::string_view word, std::uint64_t record, std::string_view prop) {
    double v = 0.0;
    const auto [ptr, ec] = fast_float::from_chars(word.data(), word.data() + word.size(), v);
    if (ptr != word.data() + word.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
        fail(record, "expected a number for " + std::string(prop) + ", got \"" + std::string(word.substr(0, 40)) +
                         "\"");
    return v;
}

// Every property takes its words; the line must hold no more.
Point AsciiBody::vertex(const Element& e, const VertexColumns& c, std::string_view line, std::uint64_t record) {
    words_ = words_of(line);
    std::size_t w = 0;
    Point p;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
        if (w >= words_.size()) fail(record, "too few values (" + std::to_string(words_.size()) + ")");
        if (e.props[k].list) {
            const double n = number(words_[w++], record, e.props[k].name);
            if (n < 0 || n != std::floor(n)) fail(record, "bad list length for " + e.props[k].name);
            if (n > static_cast<double>(words_.size() - w))
                fail(record, "list " + e.props[k].name + " has more items than the line");
            w += static_cast<std::size_t>(n);
            continue;
        }
        if (k == c.x) p.x = number(words_[w], record, "x");
        if (k == c.y) p.y = number(words_[w], record, "y");
        ++w;
    }
    if (w != words_.size())
        fail(record, "expected " + std::to_string(w) + " values, got " + std::to_string(words_.size()));
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) fail(record, not_finite_message(p));
    return p;
}

}  // namespace peel::io::detail::ply
