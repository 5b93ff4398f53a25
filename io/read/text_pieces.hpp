// A text point file parsed piece by piece, for the chunked reader.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io::detail {

// Parses consecutive pieces of one text point file, each made of whole lines
// (the first holds the header line, if any); errors give the file's line numbers.
class TextPieces {
public:
    explicit TextPieces(std::string name);
    ~TextPieces();

    // The points of the next piece. Throws IoError naming the file and line.
    std::vector<Point> parse(std::string_view piece);
    // After the last piece: throws IoError when the file held bytes but no point line.
    void finish() const;
    // Goes on in the middle of the body: head is the file's text before its
    // body (text_body_offset), the next piece starts after lines_before lines.
    void resume(std::string_view head, std::size_t lines_before);

private:
    struct State;
    std::string name_;
    std::unique_ptr<State> state_;
};

// The line breaks (as the parser counts them) and the data lines (neither
// blank nor comment) of a piece of whole lines.
struct TextLineCounts {
    std::uint64_t lines = 0;
    std::uint64_t data_lines = 0;
};
TextLineCounts count_text_lines(std::string_view piece);

// Where the body of a text file of size bytes starts (past a byte order mark,
// blank and comment lines and a header: its first point line), and the lines before it.
struct TextBody {
    std::uint64_t offset = 0;
    std::uint64_t lines_before = 0;
};
class FileHandle;
TextBody text_body_of(const FileHandle& file, std::uint64_t size);

}  // namespace peel::io::detail
