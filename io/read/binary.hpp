// Helpers shared by the binary readers: byte-order loads and the parallel record fill.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "peel/io/error.hpp"
#include "peel/types.hpp"

namespace peel::io::detail {

// Records per task of the parallel fill.
constexpr std::size_t kRecordGrain = std::size_t{1} << 16;

// Reverses the bytes of an unsigned integer.
template <class U>
U byteswapped(U v) {
    if constexpr (sizeof(U) == 1) return v;
    else if constexpr (sizeof(U) == 2) return __builtin_bswap16(v);
    else if constexpr (sizeof(U) == 4) return __builtin_bswap32(v);
    else return __builtin_bswap64(v);
}

// The unsigned integer type of a size.
template <std::size_t N>
using UnsignedOf = std::conditional_t<N == 1, std::uint8_t,
                   std::conditional_t<N == 2, std::uint16_t, std::conditional_t<N == 4, std::uint32_t, std::uint64_t>>>;

// Loads a T stored at p in little (big = false) or big endian byte order.
template <class T>
T load(const char* p, bool big) {
    using U = UnsignedOf<sizeof(T)>;
    U bits;
    std::memcpy(&bits, p, sizeof bits);
    if (big != (std::endian::native == std::endian::big)) bits = byteswapped(bits);
    return std::bit_cast<T>(bits);
}

// Loads a little-endian T at p.
template <class T>
T load_le(const char* p) { return load<T>(p, false); }

// Shortest text of a double ("nan", "inf", "1.5").
inline std::string number_text(double v) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, v).ptr;
    return std::string(text, static_cast<std::size_t>(end - text));
}

// "coordinate is not finite: x = nan" for a point with a non-finite coordinate.
inline std::string not_finite_message(Point p) {
    const bool x_bad = !std::isfinite(p.x);
    return std::string("coordinate is not finite: ") + (x_bad ? "x = " : "y = ") + number_text(x_bad ? p.x : p.y);
}

// The error for a record (1-based) whose coordinates are not both finite.
inline IoError not_finite_error(const std::string& name, std::string_view word, std::size_t record, Point p) {
    return IoError(name, record, std::string(word) + " " + std::to_string(record) + ": " + not_finite_message(p));
}

// Fills points[i] = point_at(i) for every i in parallel; throws the
// not-finite error of the first such record (word names a record: "vertex";
// records are numbered from first_record + 1).
template <class PointAt>
void fill_points(std::vector<Point>& points, PointAt point_at, const std::string& name, std::string_view word,
                 std::size_t first_record = 0) {
    std::atomic<std::size_t> first_bad{points.size()};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), kRecordGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          bool bad = false;
                          for (std::size_t i = r.begin(); i < r.end(); ++i) {
                              const Point p = point_at(i);
                              points[i] = p;
                              bad |= !std::isfinite(p.x) || !std::isfinite(p.y);
                          }
                          if (!bad) return;
                          for (std::size_t i = r.begin(); i < r.end(); ++i) {
                              if (std::isfinite(points[i].x) && std::isfinite(points[i].y)) continue;
                              std::size_t seen = first_bad.load();
                              while (i < seen && !first_bad.compare_exchange_weak(seen, i)) {}
                              break;
                          }
                      });
    const std::size_t bad = first_bad.load();
    if (bad < points.size()) throw not_finite_error(name, word, first_record + bad + 1, points[bad]);
}

}  // namespace peel::io::detail
