// Reader for PLY: the x and y properties of the `vertex` element; every other
// property and element is skipped (lists included), in all three encodings.
#include "peel/io/ply_reader.hpp"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <exception>
#include <optional>
#include <stdexcept>

#include "peel/io/error.hpp"
#include "read/binary.hpp"
#include "read/file_data.hpp"
#include "read/ply_layout.hpp"

namespace peel::io {
namespace {

enum class Encoding { ascii, little, big };
enum class Scalar { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

// Every scalar type name of the PLY header, both spellings.
constexpr std::array<std::pair<std::string_view, Scalar>, 16> kScalarNames{{
    {"char", Scalar::int8},     {"int8", Scalar::int8},       {"uchar", Scalar::uint8},
    {"uint8", Scalar::uint8},   {"short", Scalar::int16},     {"int16", Scalar::int16},
    {"ushort", Scalar::uint16}, {"uint16", Scalar::uint16},   {"int", Scalar::int32},
    {"int32", Scalar::int32},   {"uint", Scalar::uint32},     {"uint32", Scalar::uint32},
    {"float", Scalar::float32}, {"float32", Scalar::float32}, {"double", Scalar::float64},
    {"float64", Scalar::float64},
}};

// Bytes of a scalar type.
std::size_t size_of(Scalar t) {
    constexpr std::array<std::size_t, 8> sizes{1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[static_cast<std::size_t>(t)];
}

// One property: a scalar, or a list (count type, then items).
struct Property {
    std::string name;
    Scalar type = Scalar::float32;  // the item type of a list
    bool list = false;
    Scalar count_type = Scalar::uint8;
};

// One element: its name, record count and properties.
struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> props;

    // Bytes of one record when it holds no list, else none.
    std::optional<std::size_t> fixed_size() const {
        std::size_t size = 0;
        for (const Property& p : props) {
            if (p.list) return std::nullopt;
            size += size_of(p.type);
        }
        return size;
    }
};

// The header: encoding, elements, where the body starts (and on which line).
struct Header {
    Encoding encoding = Encoding::ascii;
    std::vector<Element> elements;
    std::size_t body = 0;
    std::size_t body_line = 0;  // lines before the body
};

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
            if (w[0] == "format") format_seen = true, h_.encoding = encoding(w);
            else if (w[0] == "element") h_.elements.push_back(element(w));
            else if (w[0] == "property") property(w);
            else fail("PLY header: unexpected line \"" + std::string(line) + "\"");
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

// Offset of property k within a record of e, which holds no list before it.
std::size_t fixed_offset_of(const Element& e, std::size_t k) {
    std::size_t off = 0;
    for (std::size_t i = 0; i < k; ++i) off += size_of(e.props[i].type);
    return off;
}

// Where x and y sit among the vertex properties.
struct VertexColumns {
    std::size_t element = 0;
    std::size_t x = 0;
    std::size_t y = 0;
};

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

// ------------------------------------------------------------------ binary

// Loads a binary scalar of type t at p as a double.
double load_scalar(const char* p, Scalar t, bool big) {
    switch (t) {
        case Scalar::int8: return static_cast<signed char>(*p);
        case Scalar::uint8: return static_cast<unsigned char>(*p);
        case Scalar::int16: return detail::load<std::int16_t>(p, big);
        case Scalar::uint16: return detail::load<std::uint16_t>(p, big);
        case Scalar::int32: return detail::load<std::int32_t>(p, big);
        case Scalar::uint32: return detail::load<std::uint32_t>(p, big);
        case Scalar::float32: return detail::load<float>(p, big);
        case Scalar::float64: return detail::load<double>(p, big);
    }
    return 0.0;
}

// Walks the binary body element by element.
class BinaryBody {
public:
    BinaryBody(std::string_view data, const Header& h, const std::string& name)
        : data_(data), pos_(h.body), big_(h.encoding == Encoding::big), name_(name) {}

    // Steps over every record of an element; throws when the data ends inside one.
    void skip(const Element& e) {
        if (const auto size = e.fixed_size()) return skip_fixed(e, *size);
        for (std::uint64_t r = 0; r < e.count; ++r) pos_ = record_end(e, pos_, r + 1);
    }

    // Reads x, y of every vertex record.
    std::vector<Point> vertices(const Element& e, const VertexColumns& c) {
        if (const auto size = e.fixed_size()) return fixed_vertices(e, c, *size);
        return variable_vertices(e, c);
    }

private:
    // Records of one size: checked against the file size first, then decoded in parallel.
    std::vector<Point> fixed_vertices(const Element& e, const VertexColumns& c, std::size_t size) {
        const Scalar tx = e.props[c.x].type, ty = e.props[c.y].type;
        const std::size_t base = pos_, ox = fixed_offset_of(e, c.x), oy = fixed_offset_of(e, c.y);
        skip_fixed(e, size);  // the size check comes before the allocation
        std::vector<Point> points = detail::point_buffer(e.count);
        const auto point_at = [&](std::size_t i) {
            const char* rec = data_.data() + base + i * size;
            return Point{load_scalar(rec + ox, tx, big_), load_scalar(rec + oy, ty, big_)};
        };
        detail::fill_points(points, point_at, name_, "vertex");
        return points;
    }

    // Records with lists: walked one after the other.
    std::vector<Point> variable_vertices(const Element& e, const VertexColumns& c) {
        const Scalar tx = e.props[c.x].type, ty = e.props[c.y].type;
        std::vector<Point> points;
        points.reserve(std::min<std::uint64_t>(e.count, (data_.size() - pos_) / min_record_size(e)));
        for (std::size_t i = 0; i < e.count; ++i) {
            const std::size_t end = record_end(e, pos_, i + 1);
            const char* rec = data_.data() + pos_;
            const Point p{load_scalar(rec + offset_of(e, c.x, rec), tx, big_),
                          load_scalar(rec + offset_of(e, c.y, rec), ty, big_)};
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw detail::not_finite_error(name_, "vertex", i + 1, p);
            points.push_back(p);
            pos_ = end;
        }
        return points;
    }

    // Throws the truncation error for a record (1-based) of e.
    [[noreturn]] void truncated(const Element& e, std::uint64_t record) {
        throw IoError(name_, record, truncated_message(e, record));
    }
    // Bytes of the shortest possible record (every list empty).
    static std::size_t min_record_size(const Element& e) {
        std::size_t size = 0;
        for (const Property& p : e.props) size += p.list ? size_of(p.count_type) : size_of(p.type);
        return size;
    }
    // Steps over count records of size bytes; throws when the file is shorter.
    void skip_fixed(const Element& e, std::size_t size) {
        const std::size_t available = data_.size() - pos_;
        if (size > 0 && e.count > available / size) truncated(e, available / size + 1);
        pos_ += e.count * size;
    }
    // Offset of property k within the record at rec (lists before it are read from rec).
    std::size_t offset_of(const Element& e, std::size_t k, const char* rec) const {
        std::size_t off = 0;
        for (std::size_t i = 0; i < k; ++i) {
            const Property& p = e.props[i];
            if (!p.list) off += size_of(p.type);
            else off += size_of(p.count_type) + list_length(p, rec + off) * size_of(p.type);
        }
        return off;
    }
    // The item count of a list property stored at at.
    std::uint64_t list_length(const Property& p, const char* at) const {
        const double n = load_scalar(at, p.count_type, big_);
        return n < 0 ? 0 : static_cast<std::uint64_t>(n);
    }
    // Offset just past the record (1-based number record) of e starting at pos.
    std::size_t record_end(const Element& e, std::size_t pos, std::uint64_t record) {
        for (const Property& p : e.props) {
            const std::size_t count_size = p.list ? size_of(p.count_type) : size_of(p.type);
            if (data_.size() - pos < count_size) truncated(e, record);
            if (!p.list) {
                pos += count_size;
                continue;
            }
            const double n = load_scalar(data_.data() + pos, p.count_type, big_);
            if (n < 0)
                throw IoError(name_, record, e.name + " " + std::to_string(record) + ": list " + p.name +
                                                 " has a negative length");
            pos += count_size;
            const auto bytes = static_cast<std::uint64_t>(n) * size_of(p.type);
            if (data_.size() - pos < bytes) truncated(e, record);
            pos += bytes;
        }
        return pos;
    }

    std::string_view data_;
    std::size_t pos_;
    bool big_;
    const std::string& name_;
};

// Parses a binary body: elements before and after the vertex element are walked, so a truncated one is found.
std::vector<Point> parse_binary(std::string_view data, const Header& h, const VertexColumns& c,
                                const std::string& name) {
    BinaryBody body(data, h, name);
    std::vector<Point> points;
    for (std::size_t e = 0; e < h.elements.size(); ++e) {
        if (e == c.element) points = body.vertices(h.elements[e], c);
        else body.skip(h.elements[e]);
    }
    return points;
}

// ------------------------------------------------------------------ ascii

// Ascii bodies at least this long are parsed in chunks of about this size, in parallel.
constexpr std::size_t kAsciiParallelMin = std::size_t{1} << 20;
constexpr std::size_t kAsciiChunk = std::size_t{1} << 20;

// Walks the ascii body: one record per non-blank line.
class AsciiBody {
public:
    AsciiBody(std::string_view data, const Header& h, const std::string& name)
        : data_(data), pos_(h.body), line_(h.body_line), name_(name) {}

    // Steps over the lines of an element's records.
    void skip(const Element& e) {
        std::string_view line;
        for (std::uint64_t r = 0; r < e.count; ++r)
            if (!next(line)) truncated(e, r + 1);
    }

    // A body piece: the data from pos on, whose first line is line + 1 of the file.
    AsciiBody(std::string_view data, std::size_t pos, std::size_t line, const std::string& name)
        : data_(data), pos_(pos), line_(line), name_(name) {}

    // Walks the records from record `record` (0-based) of element `element` on
    // until the data ends, appending the vertices' points; both are moved on.
    void walk(const Header& h, const VertexColumns& c, std::size_t& element, std::uint64_t& record,
              std::vector<Point>& out) {
        std::string_view line;
        while (element < h.elements.size()) {
            const Element& e = h.elements[element];
            if (record == e.count) {
                ++element, record = 0;
                continue;
            }
            if (!next(line)) return;
            ++record;
            if (element == c.element) out.push_back(vertex(e, c, line, record));
        }
    }
    // Lines read so far (with those before the data).
    std::size_t line() const { return line_; }
    // Throws the truncation error of the record after `record` of e, on the line after the last.
    [[noreturn]] void truncated_after(const Element& e, std::uint64_t record) { truncated(e, record + 1); }

    // Reads x, y of every vertex record; a large body in chunks in parallel.
    std::vector<Point> vertices(const Element& e, const VertexColumns& c) {
        const std::size_t left = pos_ < data_.size() ? data_.size() - pos_ : 0;
        if (left >= kAsciiParallelMin) {
            if (auto points = vertices_in_chunks(e, c)) return std::move(*points);
        }
        std::vector<Point> points;
        points.reserve(std::min<std::uint64_t>(e.count, left / 4 + 1));  // a line holds >= 4 bytes, or ends the file
        std::string_view line;
        for (std::uint64_t r = 1; r <= e.count; ++r) {
            if (!next(line)) truncated(e, r);
            points.push_back(vertex(e, c, line, r));
        }
        return points;
    }

private:
    // A piece of the body cut at a line boundary: its lines and non-blank lines.
    struct Chunk {
        std::size_t begin = 0, end = 0;
        std::size_t lines = 0, records = 0;
        std::size_t lines_before = 0, records_before = 0;
    };

    // Cuts the rest of the data into chunks of about kAsciiChunk bytes ending after a LF.
    std::vector<Chunk> cut_chunks() const {
        std::vector<Chunk> chunks;
        for (std::size_t begin = pos_; begin < data_.size();) {
            std::size_t end = data_.find('\n', std::min(begin + kAsciiChunk, data_.size()) - 1);
            end = end == std::string_view::npos ? data_.size() : end + 1;
            chunks.push_back({begin, end});
            begin = end;
        }
        return chunks;
    }

    // Counts lines and records per chunk in parallel and places the chunks.
    void count_chunks(std::vector<Chunk>& chunks) const {
        std::size_t lines_before = line_;
        tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t i) {
            AsciiBody body(data_.substr(0, chunks[i].end), chunks[i].begin, 0, name_);
            std::string_view line;
            while (body.next(line)) ++chunks[i].records;
            chunks[i].lines = body.line_;
        });
        std::size_t records = 0;
        for (Chunk& chunk : chunks) {
            chunk.lines_before = lines_before;
            chunk.records_before = records;
            lines_before += chunk.lines;
            records += chunk.records;
        }
    }

    // Parses the vertex lines chunk by chunk in parallel; none when the file holds
    // too few lines (the sequential parse then reports where it ends).
    std::optional<std::vector<Point>> vertices_in_chunks(const Element& e, const VertexColumns& c) {
        std::vector<Chunk> chunks = cut_chunks();
        count_chunks(chunks);
        if (chunks.back().records_before + chunks.back().records < e.count) return std::nullopt;
        std::size_t used = 0;
        while (chunks[used].records_before + chunks[used].records < e.count) ++used;
        std::vector<Point> points = detail::point_buffer(e.count);
        std::vector<std::exception_ptr> errors(used + 1);
        tbb::parallel_for(std::size_t{0}, used + 1, [&](std::size_t i) {
            const Chunk& chunk = chunks[i];
            AsciiBody body(data_.substr(0, chunk.end), chunk.begin, chunk.lines_before, name_);
            const std::size_t n = std::min<std::size_t>(chunk.records, e.count - chunk.records_before);
            std::string_view line;
            try {
                for (std::size_t r = 0; r < n && body.next(line); ++r)
                    points[chunk.records_before + r] = body.vertex(e, c, line, chunk.records_before + r + 1);
            } catch (...) {
                errors[i] = std::current_exception();
            }
            if (i == used) pos_ = body.pos_, line_ = body.line_;
        });
        for (const std::exception_ptr& error : errors)
            if (error) std::rethrow_exception(error);
        return points;
    }

private:
    // Throws an error about vertex record on the current line.
    [[noreturn]] void fail(std::uint64_t record, const std::string& what) {
        throw IoError(name_, line_, "vertex " + std::to_string(record) + ": " + what);
    }
    // Reports the line the missing record should have been on.
    [[noreturn]] void truncated(const Element& e, std::uint64_t record) {
        throw IoError(name_, line_ + 1, truncated_message(e, record));
    }
    // The next non-blank line; false at the end of the data.
    bool next(std::string_view& line) {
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
    // Reads one number word.
    double number(std::string_view word, std::uint64_t record, std::string_view prop) {
        double v = 0.0;
        const auto [ptr, ec] = fast_float::from_chars(word.data(), word.data() + word.size(), v);
        if (ptr != word.data() + word.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
            fail(record, "expected a number for " + std::string(prop) + ", got \"" + std::string(word.substr(0, 40)) +
                             "\"");
        return v;
    }
    // The x, y of one vertex line; lists are stepped over by their counts.
    Point vertex(const Element& e, const VertexColumns& c, std::string_view line, std::uint64_t record) {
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
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) fail(record, detail::not_finite_message(p));
        return p;
    }

    std::string_view data_;
    std::size_t pos_;
    std::size_t line_;
    const std::string& name_;
    std::vector<std::string_view> words_;
};

// Parses an ascii body.
std::vector<Point> parse_ascii(std::string_view data, const Header& h, const VertexColumns& c,
                               const std::string& name) {
    AsciiBody body(data, h, name);
    std::vector<Point> points;
    for (std::size_t e = 0; e < h.elements.size(); ++e) {
        if (e == c.element) points = body.vertices(h.elements[e], c);
        else body.skip(h.elements[e]);
    }
    return points;
}

}  // namespace

namespace detail {

std::optional<PlyRecords> ply_fixed_records(std::string_view head, std::uint64_t file_size, const std::string& name) {
    if (head.find("end_header") == std::string_view::npos) return std::nullopt;
    const Header h = HeaderParser(head, name).parse();
    const VertexColumns c = vertex_columns(h, name);
    if (h.encoding == Encoding::ascii) return std::nullopt;
    for (std::size_t k = 0; k <= c.element; ++k)
        if (!h.elements[k].fixed_size()) return std::nullopt;
    PlyRecords r;
    r.big = h.encoding == Encoding::big;
    std::uint64_t pos = h.body;
    for (std::size_t k = 0; k < h.elements.size(); ++k) {
        const Element& e = h.elements[k];
        if (!e.fixed_size()) {  // after the vertices: walked by ply_check_tail, unless an error comes first
            if (r.trailing_error.empty()) r.tail_lists = true, r.tail_element = k, r.tail_offset = pos;
            break;
        }
        const std::size_t size = *e.fixed_size();
        const std::uint64_t available = file_size > pos ? file_size - pos : 0;
        const bool short_of = size > 0 && e.count > available / size;
        const std::uint64_t record = short_of ? available / size + 1 : 0;
        if (k == c.element) {
            if (short_of) throw IoError(name, record, truncated_message(e, record));
            r.offset = pos, r.stride = size, r.count = e.count;
            r.x = fixed_offset_of(e, c.x), r.y = fixed_offset_of(e, c.y);
            r.x_type = static_cast<unsigned char>(e.props[c.x].type);
            r.y_type = static_cast<unsigned char>(e.props[c.y].type);
        } else if (short_of) {
            if (k < c.element) throw IoError(name, record, truncated_message(e, record));
            if (r.trailing_error.empty()) r.trailing_error = truncated_message(e, record), r.trailing_record = record;
        }
        pos += e.count * size;
    }
    return r;
}

bool ply_ascii_body(std::string_view head, const std::string& name) {
    if (head.find("end_header") == std::string_view::npos) return false;
    return HeaderParser(head, name).parse().encoding == Encoding::ascii;
}

// Where the walk stands between pieces.
struct PlyAsciiPieces::State {
    Header header;
    VertexColumns columns;
    std::size_t element = 0;
    std::uint64_t record = 0;
    std::size_t line = 0;
};

PlyAsciiPieces::PlyAsciiPieces(std::string_view head, std::string name) : name_(std::move(name)) {
    Header h = HeaderParser(head, name_).parse();
    const VertexColumns c = vertex_columns(h, name_);
    if (h.encoding != Encoding::ascii) throw std::invalid_argument("PlyAsciiPieces: not an ascii PLY file");
    state_ = std::make_unique<State>(State{std::move(h), c, 0, 0, 0});
    state_->line = state_->header.body_line;
}

PlyAsciiPieces::~PlyAsciiPieces() = default;

std::size_t PlyAsciiPieces::body_offset() const { return state_->header.body; }

std::vector<Point> PlyAsciiPieces::parse(std::string_view piece) {
    std::vector<Point> points;
    AsciiBody body(piece, 0, state_->line, name_);
    body.walk(state_->header, state_->columns, state_->element, state_->record, points);
    state_->line = body.line();
    return points;
}

bool PlyAsciiPieces::done() const { return state_->element >= state_->header.elements.size(); }

void PlyAsciiPieces::finish() const {
    if (done()) return;
    AsciiBody body({}, 0, state_->line, name_);
    body.truncated_after(state_->header.elements[state_->element], state_->record);
}

namespace {

// A file read from an offset on through a buffer, for records of any length.
class FileCursor {
public:
    FileCursor(const std::string& path, std::uint64_t offset)
        : file_(path), file_path_(path), size_(regular_file_size(path)), next_(offset) {}

    // Bytes from the current position to the end of the file.
    std::uint64_t left() const { return size_ > position() ? size_ - position() : 0; }
    // The next n bytes (n <= left()), read in if needed.
    const char* fetch(std::size_t n) {
        if (end_ - at_ < n) {
            buffer_.erase(0, at_), end_ -= at_, at_ = 0;
            const std::size_t want = std::max(n - end_, kPiece);
            buffer_.resize(end_ + want);
            const std::size_t got = file_.read_at(next_, buffer_.data() + end_, want);
            end_ += got, next_ += got;
            buffer_.resize(end_);
            if (end_ - at_ < n) throw IoError(file_path_, 0, "the file shrank while it was read");
        }
        return buffer_.data() + at_;
    }
    // Steps over n bytes (n <= left()).
    void skip(std::uint64_t n) {
        if (end_ - at_ >= n) return void(at_ += static_cast<std::size_t>(n));
        next_ += n - (end_ - at_);
        buffer_.clear(), at_ = end_ = 0;
    }

private:
    static constexpr std::size_t kPiece = std::size_t{1} << 22;
    std::uint64_t position() const { return next_ - (end_ - at_); }

    FileHandle file_;
    std::string file_path_;
    std::uint64_t size_;
    std::uint64_t next_;  // file offset of buffer_'s end
    std::string buffer_;
    std::size_t at_ = 0, end_ = 0;
};

// Steps over one record (1-based number record) of e with lists; throws as BinaryBody::record_end.
void skip_record(FileCursor& in, const Element& e, std::uint64_t record, bool big, const std::string& name) {
    for (const Property& p : e.props) {
        const std::size_t count_size = p.list ? size_of(p.count_type) : size_of(p.type);
        if (in.left() < count_size) throw IoError(name, record, truncated_message(e, record));
        if (!p.list) {
            in.skip(count_size);
            continue;
        }
        const double n = load_scalar(in.fetch(count_size), p.count_type, big);
        if (n < 0)
            throw IoError(name, record, e.name + " " + std::to_string(record) + ": list " + p.name + " has a negative length");
        in.skip(count_size);
        const auto bytes = static_cast<std::uint64_t>(n) * size_of(p.type);
        if (in.left() < bytes) throw IoError(name, record, truncated_message(e, record));
        in.skip(bytes);
    }
}

}  // namespace

void ply_check_tail(std::string_view head, const std::string& path, const PlyRecords& records) {
    if (!records.tail_lists) return;
    const Header h = HeaderParser(head, path).parse();
    FileCursor in(path, records.tail_offset);
    for (std::size_t k = records.tail_element; k < h.elements.size(); ++k) {
        const Element& e = h.elements[k];
        if (const auto size = e.fixed_size()) {
            if (*size > 0 && e.count > in.left() / *size) throw IoError(path, in.left() / *size + 1, truncated_message(e, in.left() / *size + 1));
            in.skip(e.count * *size);
            continue;
        }
        for (std::uint64_t r = 1; r <= e.count; ++r) skip_record(in, e, r, records.big, path);
    }
}

std::vector<Point> ply_records(const char* base, std::size_t count, const PlyRecords& r, const std::string& name,
                               std::uint64_t first_record) {
    const auto tx = static_cast<Scalar>(r.x_type), ty = static_cast<Scalar>(r.y_type);
    std::vector<Point> points = point_buffer(count);
    const auto point_at = [&](std::size_t i) {
        const char* rec = base + i * r.stride;
        return Point{load_scalar(rec + r.x, tx, r.big), load_scalar(rec + r.y, ty, r.big)};
    };
    fill_points(points, point_at, name, "vertex", first_record);
    return points;
}

}  // namespace detail

// Header, then the body in its encoding.
std::vector<Point> parse_ply_points(std::string_view data, const std::string& name) {
    const Header h = HeaderParser(data, name).parse();
    const VertexColumns c = vertex_columns(h, name);
    if (h.encoding == Encoding::ascii) return parse_ascii(data, h, c, name);
    return parse_binary(data, h, c, name);
}

// Maps the file and parses it.
std::vector<Point> read_ply_points(const std::string& path) {
    const detail::FileData file(path);
    return parse_ply_points(file.bytes(), path);
}

}  // namespace peel::io
