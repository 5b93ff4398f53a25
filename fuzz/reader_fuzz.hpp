// The body shared by the binary reader fuzzers: parse arbitrary bytes with one
// reader. Any crash, sanitizer report or exception other than IoError is a bug;
// so is a non-finite point, or an error that does not name the input, or (with
// a file extension) a point stream that reads other points or fails otherwise.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "peel/io/error.hpp"
#include "peel/io/point_stream.hpp"
#include "peel/io/read_points.hpp"
#include "peel/types.hpp"

namespace peel::fuzz {

// The points of parse(bytes, path), or the message of its IoError.
template <class Parse>
std::pair<std::vector<Point>, std::string> parsed(std::string_view bytes, const std::string& path, Parse parse) {
    try {
        return {parse(bytes, path), ""};
    } catch (const io::IoError& e) {
        return {{}, e.what()};
    }
}

// Writes bytes to a file with the given extension and reads it back through
// the point stream (the streaming path's reader) in pieces of 256 bytes;
// aborts unless it gives the whole-file reader's points or error.
template <class Parse>
void check_stream(std::string_view bytes, Parse parse, const char* extension) {
    const std::string probe = std::string("x") + extension;
    if (io::detect_input_format(bytes.substr(0, 8), probe) != io::detect_input_format("", probe)) return;  // another reader's magic
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("peel-fuzz-" + std::to_string(::getpid()) + extension)).string();
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    const auto whole = parsed(bytes, path, parse);
    std::vector<Point> streamed;
    std::string error;
    try {
        io::PointStream({path}, 256).scan([&](std::span<const Point> piece) {
            streamed.insert(streamed.end(), piece.begin(), piece.end());
        });
    } catch (const io::IoError& e) {
        error = e.what();
    }
    std::filesystem::remove(path);
    if (error != whole.second || (error.empty() && streamed != whole.first)) std::abort();
}

// Runs parse(bytes, name) and checks what comes back; with an extension, the point stream too.
template <class Parse>
int check_reader(const std::uint8_t* data, std::size_t size, Parse parse, const char* stream_extension = nullptr) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    std::vector<Point> points;
    try {
        points = parse(bytes, std::string("fuzz-input"));
    } catch (const io::IoError& e) {
        if (std::string_view(e.what()).substr(0, 10) != "fuzz-input") std::abort();
        if (stream_extension) check_stream(bytes, parse, stream_extension);
        return 0;
    }
    for (const Point& p : points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
    if (stream_extension) check_stream(bytes, parse, stream_extension);
    return 0;
}

}  // namespace peel::fuzz
