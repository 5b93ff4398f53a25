// Reading PLY in pieces, for the chunked reader (read/point_stream.cpp): the
// vertex records of a binary PLY file whose elements before them all have one
// record size, and an ascii body piece by piece (other PLY files are read whole).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail {

// Where the vertex records start, their size, and where x and y sit in one.
struct PlyRecords {
    std::size_t offset = 0;
    std::size_t stride = 0;
    std::uint64_t count = 0;
    std::size_t x = 0, y = 0;              // byte offsets within a record
    unsigned char x_type = 0, y_type = 0;  // the reader's scalar type codes
    bool big = false;
    // The truncation error of an element after the vertices (empty: none),
    // which the whole-file reader reports once the vertices are read.
    std::string trailing_error;
    std::uint64_t trailing_record = 0;
    // An element after the vertices holds list properties: from the first such
    // element (tail_element, at byte tail_offset) on, ply_check_tail walks the records.
    bool tail_lists = false;
    std::size_t tail_element = 0;
    std::uint64_t tail_offset = 0;
};

// The vertex records from the file's first bytes and its size; nothing for an
// ascii body, a header longer than head, or a list property in the vertex
// element or one before it.
// Throws IoError as the whole-file reader does (header, truncation before or in the vertices).
std::optional<PlyRecords> ply_fixed_records(std::string_view head, std::uint64_t file_size, const std::string& name);

// Walks the records of the elements after the vertices from records.tail_element
// on, reading the file at path in pieces. Throws the IoError of the whole-file
// reader for the first short record or negative list length.
void ply_check_tail(std::string_view head, const std::string& path, const PlyRecords& records);

// Converts count vertex records stored at base, the first being record
// first_record (from 0). Throws IoError naming a vertex that is not finite.
std::vector<Point> ply_records(const char* base, std::size_t count, const PlyRecords& records, const std::string& name,
                               std::uint64_t first_record);

// True when head holds a whole PLY header that says ascii. Throws IoError on a bad header.
bool ply_ascii_body(std::string_view head, const std::string& name);

// An ascii PLY body read in pieces, each made of whole lines (the first
// piece starts at body_offset()): the vertex records' points as they come,
// the other elements' records stepped over, errors as the whole-file reader's.
class PlyAsciiPieces {
public:
    // Parses the header, which head holds whole. Throws IoError.
    PlyAsciiPieces(std::string_view head, std::string name);
    ~PlyAsciiPieces();

    // Where the body starts in the file.
    std::size_t body_offset() const;
    // The points of the vertex lines in the next piece. Throws IoError naming the line.
    std::vector<Point> parse(std::string_view piece);
    // True once every element's records are read (the rest of the file is not looked at).
    bool done() const;
    // Throws the truncation error of the first record missing, if any (after the last piece).
    void finish() const;

    // Goes on in the middle of the body: the next piece starts after
    // records_before records (of all elements, in order) and lines_before lines of the file.
    void resume(std::uint64_t records_before, std::size_t lines_before);
    // The lines before the body (the header's).
    std::size_t body_line() const;
    // How many of records [first, first + count) (of all elements, in order) are vertices.
    std::uint64_t vertices_among(std::uint64_t first, std::uint64_t count) const;

private:
    struct State;
    std::string name_;
    std::unique_ptr<State> state_;
};

}  // namespace peel::io::detail
