// The PLY grammar both PLY readers share (the whole-file one in ply_reader.cpp,
// the one in pieces in ply_pieces.cpp): the header, the scalar types, where x
// and y sit, the truncation message, and the walk over ascii record lines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail::ply {

enum class Encoding { ascii, little, big };
enum class Scalar { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

// Bytes of a scalar type.
std::size_t size_of(Scalar t);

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
    std::optional<std::size_t> fixed_size() const;
};

// The header: encoding, elements, where the body starts (and on which line).
struct Header {
    Encoding encoding = Encoding::ascii;
    std::vector<Element> elements;
    std::size_t body = 0;
    std::size_t body_line = 0;  // lines before the body
};

// Where x and y sit among the vertex properties.
struct VertexColumns {
    std::size_t element = 0;
    std::size_t x = 0;
    std::size_t y = 0;
};

// Parses the header at the start of data through end_header. Throws IoError naming the header line.
Header parse_header(std::string_view data, const std::string& name);

// Finds the vertex element and its x and y properties. Throws IoError.
VertexColumns vertex_columns(const Header& h, const std::string& name);

// Offset of property k within a record of e, which holds no list before it.
std::size_t fixed_offset_of(const Element& e, std::size_t k);

// "face 7: the file is truncated (the header says 9 face records)".
std::string truncated_message(const Element& e, std::uint64_t record);

// Loads a binary scalar of type t at p as a double.
double load_scalar(const char* p, Scalar t, bool big);

// Walks an ascii body: one record per non-blank line.
class AsciiBody {
public:
    // The whole body of data, as the header h places it.
    AsciiBody(std::string_view data, const Header& h, const std::string& name);
    // A body piece: the data from pos on, whose first line is line + 1 of the file.
    AsciiBody(std::string_view data, std::size_t pos, std::size_t line, const std::string& name);

    // Steps over the lines of an element's records.
    void skip(const Element& e);
    // Walks the records from record `record` (0-based) of element `element` on
    // until the data ends, appending the vertices' points; both are moved on.
    void walk(const Header& h, const VertexColumns& c, std::size_t& element, std::uint64_t& record,
              std::vector<Point>& out);
    // The next non-blank line; false at the end of the data.
    bool next(std::string_view& line);
    // The x, y of one vertex line; lists are stepped over by their counts.
    Point vertex(const Element& e, const VertexColumns& c, std::string_view line, std::uint64_t record);

    // Where the next line starts in the data.
    std::size_t pos() const { return pos_; }
    // Lines read so far (with those before the data).
    std::size_t line() const { return line_; }
    // Goes on from data offset pos, after line lines of the file.
    void resume_at(std::size_t pos, std::size_t line);

    // Reports the line the missing record (1-based) of e should have been on.
    [[noreturn]] void truncated(const Element& e, std::uint64_t record);
    // Throws the truncation error of the record after `record` of e, on the line after the last.
    [[noreturn]] void truncated_after(const Element& e, std::uint64_t record) { truncated(e, record + 1); }

private:
    // Throws an error about vertex record on the current line.
    [[noreturn]] void fail(std::uint64_t record, const std::string& what);
    // Reads one number word.
    double number(std::string_view word, std::uint64_t record, std::string_view prop);

    std::string_view data_;
    std::size_t pos_;
    std::size_t line_;
    const std::string& name_;
    std::vector<std::string_view> words_;
};

}  // namespace peel::io::detail::ply
