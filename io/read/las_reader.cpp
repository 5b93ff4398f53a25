// Reader for ASPRS LAS 1.0-1.4, point data formats 0-10: X and Y (int32 at
// the start of every point record) scaled and offset by the header.
#include "peel/io/las_reader.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "peel/io/error.hpp"
#include "read/binary.hpp"
#include "read/file_data.hpp"
#include "read/las_layout.hpp"

namespace peel::io {
namespace {

constexpr std::string_view kLazHint = "decompress it first, e.g. with laszip or pdal translate";

// Smallest public header (LAS 1.0-1.2); 1.4 adds the 64-bit counts up to 375 bytes.
constexpr std::size_t kMinHeaderSize = 227;
constexpr std::size_t kHeader14Size = 375;

// Bytes of a variable length record's header.
constexpr std::size_t kVlrHeaderSize = 54;

// Record length of point data formats 0-10 without extra bytes.
constexpr std::array<std::size_t, 11> kRecordLength{20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

// Byte offsets of the public header fields peel reads.
namespace at {
constexpr std::size_t version_major = 24, version_minor = 25, header_size = 94, point_offset = 96;
constexpr std::size_t vlr_count = 100, point_format = 104, record_length = 105, legacy_count = 107;
constexpr std::size_t x_scale = 131, y_scale = 139, x_offset = 155, y_offset = 163, count_64 = 247;
}  // namespace at

using Layout = detail::LasLayout;

// Throws an error about the header of the named file.
[[noreturn]] void fail(const std::string& name, const std::string& message) {
    throw IoError(name, 0, message);
}

// Refuses compressed data.
[[noreturn]] void refuse_laz(const std::string& name, const std::string& why) {
    fail(name, "LAZ (compressed LAS) is not supported (" + why + "); " + std::string(kLazHint));
}

// True when the path ends in ".laz", in any case.
bool has_laz_extension(const std::string& path) {
    if (path.size() < 4) return false;
    std::string ext = path.substr(path.size() - 4);
    for (char& c : ext) c = static_cast<char>(c | 0x20);
    return ext == ".laz";
}

// Throws when any variable length record is the LASzip one (user id "laszip encoded").
void check_vlrs(std::string_view data, std::size_t header_size, std::uint32_t vlr_count, const std::string& name) {
    constexpr std::string_view laszip = "laszip encoded";
    std::size_t pos = header_size;
    for (std::uint32_t i = 0; i < vlr_count && pos + kVlrHeaderSize <= data.size(); ++i) {
        if (data.substr(pos + 2, laszip.size()) == laszip) refuse_laz(name, "it has a LASzip VLR");
        pos += kVlrHeaderSize + detail::load_le<std::uint16_t>(data.data() + pos + 20);
    }
}

// A finite, non-zero scale factor and a finite offset, or an error naming the axis.
void check_transform(double scale, double shift, char axis, const std::string& name) {
    if (!std::isfinite(scale) || scale == 0.0)
        fail(name, std::string("LAS header: ") + axis + " scale factor is " + detail::number_text(scale));
    if (!std::isfinite(shift))
        fail(name, std::string("LAS header: ") + axis + " offset is " + detail::number_text(shift));
}

// The point count: the 64-bit one of a 1.4 header when set, else the legacy one.
std::uint64_t point_count(std::string_view data, const Layout& l, std::size_t header_size) {
    const std::uint64_t legacy = detail::load_le<std::uint32_t>(data.data() + at::legacy_count);
    if (l.version_minor < 4 || header_size < kHeader14Size) return legacy;
    const std::uint64_t wide = detail::load_le<std::uint64_t>(data.data() + at::count_64);
    return wide != 0 ? wide : legacy;
}

// Checks the signature, the header's length and the version; returns the header size.
std::size_t check_header(std::string_view data, Layout& l, const std::string& name) {
    if (data.substr(0, 4) != "LASF") fail(name, "not a LAS file: missing the LASF signature");
    if (data.size() < kMinHeaderSize) fail(name, "truncated LAS header");
    const unsigned major = static_cast<unsigned char>(data[at::version_major]);
    l.version_minor = static_cast<unsigned char>(data[at::version_minor]);
    if (major != 1 || l.version_minor > 4)
        fail(name, "LAS version " + std::to_string(major) + "." + std::to_string(l.version_minor) +
                       " is not supported (1.0 to 1.4 are)");
    const std::size_t header_size = detail::load_le<std::uint16_t>(data.data() + at::header_size);
    if (header_size < kMinHeaderSize || header_size > data.size())
        fail(name, "LAS header size " + std::to_string(header_size) + " is invalid");
    return header_size;
}

// Refuses LAZ: the compression bits of the format byte, a LASzip VLR, the .laz extension.
void check_not_laz(std::string_view data, std::size_t header_size, const std::string& name) {
    const unsigned format_byte = static_cast<unsigned char>(data[at::point_format]);
    if (format_byte & 0xC0)
        refuse_laz(name, "point data format " + std::to_string(format_byte) + " has the compression bit set");
    check_vlrs(data, header_size, detail::load_le<std::uint32_t>(data.data() + at::vlr_count), name);
    if (has_laz_extension(name)) refuse_laz(name, "the file name ends in .laz");
}

// Reads the point data format, the record length and the offset to the points.
void read_records(std::string_view data, std::size_t header_size, Layout& l, const std::string& name) {
    l.format = static_cast<unsigned char>(data[at::point_format]);
    if (l.format >= kRecordLength.size())
        fail(name, "LAS point data format " + std::to_string(l.format) + " is not supported (0 to 10 are)");
    l.offset = detail::load_le<std::uint32_t>(data.data() + at::point_offset);
    l.stride = detail::load_le<std::uint16_t>(data.data() + at::record_length);
    if (l.stride < kRecordLength[l.format])
        fail(name, "LAS point record length " + std::to_string(l.stride) + " is shorter than the " +
                       std::to_string(kRecordLength[l.format]) + " bytes of point data format " +
                       std::to_string(l.format));
    if (l.offset < header_size)
        fail(name, "LAS offset to point data " + std::to_string(l.offset) + " lies inside the header");
    l.count = point_count(data, l, header_size);
}

}  // namespace

namespace detail {

LasLayout las_layout(std::string_view data, const std::string& name) {
    Layout l;
    const std::size_t header_size = check_header(data, l, name);
    check_not_laz(data, header_size, name);
    read_records(data, header_size, l, name);
    for (int axis = 0; axis < 2; ++axis) {
        l.scale[axis] = detail::load_le<double>(data.data() + (axis ? at::y_scale : at::x_scale));
        l.shift[axis] = detail::load_le<double>(data.data() + (axis ? at::y_offset : at::x_offset));
        check_transform(l.scale[axis], l.shift[axis], axis ? 'y' : 'x', name);
    }
    return l;
}

std::vector<Point> las_records(const char* base, std::size_t count, const LasLayout& l, const std::string& name,
                               std::uint64_t first_record) {
    std::vector<Point> points = point_buffer(count);
    fill_points(
        points,
        [&](std::size_t i) {
            const char* record = base + i * l.stride;
            const double x = load_le<std::int32_t>(record);
            const double y = load_le<std::int32_t>(record + 4);
            return Point{x * l.scale[0] + l.shift[0], y * l.scale[1] + l.shift[1]};
        },
        name, "record", first_record);
    return points;
}

std::string las_truncated(const LasLayout& l, std::uint64_t records_held) {
    return "truncated: the header says " + std::to_string(l.count) + " point records of " + std::to_string(l.stride) +
           " bytes from offset " + std::to_string(l.offset) + ", the file holds " + std::to_string(records_held);
}

}  // namespace detail

// Header, LAZ and size checks, then the records in parallel.
std::vector<Point> parse_las_points(std::string_view data, const std::string& name) {
    const Layout l = detail::las_layout(data, name);
    const std::size_t available = data.size() > l.offset ? data.size() - l.offset : 0;
    if (l.count > available / l.stride) fail(name, detail::las_truncated(l, available / l.stride));
    return detail::las_records(data.data() + l.offset, l.count, l, name, 0);
}

// Maps the file and parses it.
std::vector<Point> read_las_points(const std::string& path) {
    const detail::FileData file(path);
    return parse_las_points(file.bytes(), path);
}

}  // namespace peel::io
