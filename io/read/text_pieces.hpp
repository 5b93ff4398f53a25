// A text point file parsed piece by piece, for the chunked reader.
#pragma once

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

private:
    struct State;
    std::string name_;
    std::unique_ptr<State> state_;
};

}  // namespace peel::io::detail
