// libFuzzer target: parse_las_points on arbitrary bytes and through the point stream (see reader_fuzz.hpp).
#include "peel/io/las_reader.hpp"
#include "reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return peel::fuzz::check_reader(data, size, peel::io::parse_las_points, ".las");
}
