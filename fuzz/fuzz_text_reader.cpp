// libFuzzer target: parse_text_points on arbitrary bytes. Any crash, sanitizer
// report or exception other than IoError is a bug; so is a non-finite point,
// or points that do not read back the same after being written as "x y" lines.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "peel/io/error.hpp"
#include "peel/io/text_reader.hpp"

namespace {

// The points as "x y" lines in shortest round-trip form.
std::string as_text(const std::vector<peel::Point>& points) {
    std::string text;
    char number[32];
    for (const peel::Point& p : points) {
        text.append(number, std::to_chars(number, number + sizeof number, p.x).ptr);
        text.push_back(' ');
        text.append(number, std::to_chars(number, number + sizeof number, p.y).ptr);
        text.push_back('\n');
    }
    return text;
}

// Aborts unless every point is finite and the points survive a write and a re-read.
void check_points(const std::vector<peel::Point>& points) {
    for (const peel::Point& p : points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
    if (peel::io::parse_text_points(as_text(points), "round-trip") != points) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    std::vector<peel::Point> points;
    try {
        points = peel::io::parse_text_points(bytes, "fuzz-input");
    } catch (const peel::io::IoError& e) {
        // An error must name the input.
        if (std::string_view(e.what()).substr(0, 10) != "fuzz-input") std::abort();
        return 0;
    }
    check_points(points);
    return 0;
}
