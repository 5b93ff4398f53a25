// The body shared by the binary reader fuzzers: parse arbitrary bytes with one
// reader. Any crash, sanitizer report or exception other than IoError is a bug;
// so is a non-finite point, or an error that does not name the input.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "peel/io/error.hpp"
#include "peel/types.hpp"

namespace peel::fuzz {

// Runs parse(bytes, name) and checks what comes back.
template <class Parse>
int check_reader(const std::uint8_t* data, std::size_t size, Parse parse) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    std::vector<Point> points;
    try {
        points = parse(bytes, std::string("fuzz-input"));
    } catch (const io::IoError& e) {
        if (std::string_view(e.what()).substr(0, 10) != "fuzz-input") std::abort();
        return 0;
    }
    for (const Point& p : points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
    return 0;
}

}  // namespace peel::fuzz
