// Binary file builders for the reader and command-line tests.
#include "binary_fixtures.hpp"

#include <array>

namespace peel::testing {

std::size_t las_record_length(unsigned format) {
    constexpr std::array<std::size_t, 11> lengths{20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
    return lengths.at(format);
}

// Header fields at their offsets; the rest of the header and records are a byte pattern.
std::string las_file(const LasSpec& spec) {
    const std::size_t header_size = spec.minor >= 4 ? 375 : spec.minor == 3 ? 235 : 227;
    const std::size_t stride = las_record_length(spec.format) + spec.extra_bytes;
    std::size_t vlr_bytes = spec.laszip_vlr ? 54 + 34 : 0;
    if (!spec.evlr)
        for (const auto& [record, body] : spec.projection) vlr_bytes += 54 + body.size();
    const std::size_t offset = header_size + vlr_bytes + spec.padding;
    std::string h(header_size, '\0');
    h.replace(0, 4, "LASF");
    h[24] = 1;
    h[25] = static_cast<char>(spec.minor);
    auto at = [&h](std::size_t pos, auto value) {
        std::string bytes;
        put(bytes, value);
        h.replace(pos, bytes.size(), bytes);
    };
    at(94, static_cast<std::uint16_t>(header_size));
    at(96, static_cast<std::uint32_t>(offset));
    at(100, static_cast<std::uint32_t>((spec.laszip_vlr ? 1 : 0) + (spec.evlr ? 0 : spec.projection.size())));
    h[104] = static_cast<char>(spec.format);
    at(105, static_cast<std::uint16_t>(stride));
    const auto n = static_cast<std::uint32_t>(spec.xs.size());
    at(107, spec.wide_count ? std::uint32_t{0} : n);
    at(131, spec.scale[0]);
    at(139, spec.scale[1]);
    at(147, 0.01);
    at(155, spec.offset[0]);
    at(163, spec.offset[1]);
    if (spec.minor >= 4) at(247, static_cast<std::uint64_t>(spec.xs.size()));
    std::string out = h;
    if (spec.laszip_vlr) {
        std::string vlr(54, '\0');
        vlr.replace(2, 14, "laszip encoded");
        std::string fields;
        put(fields, std::uint16_t{22204});  // record id
        put(fields, std::uint16_t{34});     // bytes after the VLR header
        vlr.replace(18, 4, fields);
        out += vlr + std::string(34, 'z');
    }
    const auto projection_record = [](std::uint16_t record, const std::string& body, bool extended) {
        std::string r(extended ? 60 : 54, '\0');
        r.replace(2, 15, "LASF_Projection");
        std::string fields;
        put(fields, record);
        if (extended) put(fields, static_cast<std::uint64_t>(body.size()));
        else put(fields, static_cast<std::uint16_t>(body.size()));
        r.replace(18, fields.size(), fields);
        return r + body;
    };
    if (!spec.evlr)
        for (const auto& [record, body] : spec.projection) out += projection_record(record, body, false);
    out += std::string(spec.padding, '\x5a');
    for (std::size_t i = 0; i < spec.xs.size(); ++i) {
        std::string record;
        put(record, spec.xs[i]);
        put(record, spec.ys[i]);
        put(record, static_cast<std::int32_t>(i));  // z
        for (std::size_t k = record.size(); k < stride; ++k) record.push_back(static_cast<char>(0xA0 + k % 50));
        out += record;
    }
    if (spec.evlr && spec.minor >= 4 && !spec.projection.empty()) {
        std::string fields;
        put(fields, static_cast<std::uint64_t>(out.size()));
        put(fields, static_cast<std::uint32_t>(spec.projection.size()));
        out.replace(235, fields.size(), fields);
        for (const auto& [record, body] : spec.projection) out += projection_record(record, body, true);
    }
    return out;
}

std::vector<Point> las_points(const LasSpec& spec) {
    std::vector<Point> points;
    for (std::size_t i = 0; i < spec.xs.size(); ++i)
        points.push_back({spec.xs[i] * spec.scale[0] + spec.offset[0], spec.ys[i] * spec.scale[1] + spec.offset[1]});
    return points;
}

// Magic, version, header length, the dict padded with spaces to a multiple of 64, the data.
std::string npy_file(const std::string& descr, const std::string& shape, bool fortran, unsigned major,
                     const std::vector<double>& values) {
    std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
                       ", 'shape': " + shape + ", }";
    const std::size_t prefix = major == 1 ? 10 : 12;
    while ((prefix + dict.size() + 1) % 64 != 0) dict += ' ';
    dict += '\n';
    std::string out = "\x93NUMPY";
    out += static_cast<char>(major);
    out += '\0';
    if (major == 1) put(out, static_cast<std::uint16_t>(dict.size()));
    else put(out, static_cast<std::uint32_t>(dict.size()));
    out += dict;
    const bool big = descr[0] == '>';
    for (double v : values) {
        if (descr.substr(1) == "f4") put(out, static_cast<float>(v), big);
        else put(out, v, big);
    }
    return out;
}

std::vector<double> npy_rows(const std::vector<Point>& points, std::size_t cols) {
    std::vector<double> values;
    for (std::size_t i = 0; i < points.size(); ++i) {
        values.push_back(points[i].x);
        values.push_back(points[i].y);
        if (cols == 3) values.push_back(static_cast<double>(i));
    }
    return values;
}

std::string ply_file(const std::vector<Point>& points, bool big) {
    std::string out = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex " + std::to_string(points.size()) +
                      "\nproperty double x\nproperty double y\nend_header\n";
    for (const Point& p : points) {
        put(out, p.x, big);
        put(out, p.y, big);
    }
    return out;
}

}  // namespace peel::testing
