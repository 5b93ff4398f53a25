// libFuzzer target: parse_ply_points on arbitrary bytes and through the point stream (see reader_fuzz.hpp).
#include "peel/io/ply_reader.hpp"
#include "reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return peel::fuzz::check_reader(data, size, peel::io::parse_ply_points, ".ply");
}
