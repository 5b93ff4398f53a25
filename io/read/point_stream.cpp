// Chunked reading: NPY rows, LAS and binary PLY records and text lines in pieces.
#include "peel/io/point_stream.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "peel/io/error.hpp"
#include "peel/io/read_points.hpp"
#include "read/binary.hpp"
#include "read/file_data.hpp"
#include "read/las_layout.hpp"
#include "read/npy_layout.hpp"
#include "read/ply_pieces.hpp"
#include "read/text_pieces.hpp"

namespace peel::io {
namespace {

constexpr std::size_t kHeadBytes = std::size_t{1} << 16;    // enough for any NPY header peel accepts
constexpr std::size_t kLasHeadBytes = std::size_t{1} << 20;  // a LAS header and its variable length records
constexpr std::size_t kPlyHeadBytes = std::size_t{1} << 20;  // longer PLY headers are read with their file
constexpr std::uint64_t kTextBytesPerPoint = 20;

// The first bytes of a file.
std::string head_of(const detail::FileHandle& file, std::size_t bytes) {
    std::string head(bytes, '\0');
    head.resize(file.read_at(0, head.data(), bytes));
    return head;
}

// Where a file's fixed-size point records lie.
struct Records {
    std::uint64_t offset = 0;
    std::size_t stride = 1;
    std::uint64_t count = 0;
};

// The whole records a regular file holds (all there can be for a pipe, whose reads find the end).
std::uint64_t records_held(const std::string& path, const Records& r) {
    const std::uint64_t bytes = detail::regular_file_size(path);
    if (bytes == 0) return std::numeric_limits<std::uint64_t>::max();
    return bytes > r.offset ? (bytes - r.offset) / r.stride : 0;
}

// Visits decode(bytes, count, first record) of records [begin, end), read in
// pieces of about piece_bytes. A file short of records fails with
// short_of(records held), before any piece when its size says so, as the
// whole-file readers do.
template <class Decode, class ShortOf>
void scan_record_range(const std::string& path, const Records& r, std::uint64_t begin, std::uint64_t end,
                       std::size_t piece_bytes, Decode decode, ShortOf short_of,
                       const std::function<void(std::span<const Point>)>& visit) {
    if (const std::uint64_t held = records_held(path, r); held < r.count) throw IoError(path, 0, short_of(held));
    const detail::FileHandle file(path);
    const std::size_t per_piece = std::max<std::size_t>(1, piece_bytes / r.stride);
    std::unique_ptr<char[]> buffer(new char[per_piece * r.stride]);
    for (std::uint64_t record = begin; record < end;) {
        const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(per_piece, end - record));
        const std::size_t got = file.read_at(r.offset + record * r.stride, buffer.get(), want * r.stride);
        if (got < want * r.stride) throw IoError(path, 0, short_of(record + got / r.stride));
        visit(decode(buffer.get(), want, record));
        record += want;
    }
}

// Visits every record of the file (see scan_record_range).
template <class Decode, class ShortOf>
void scan_records(const std::string& path, const Records& r, std::size_t piece_bytes, Decode decode, ShortOf short_of,
                  const std::function<void(std::span<const Point>)>& visit) {
    scan_record_range(path, r, 0, r.count, piece_bytes, decode, short_of, visit);
}

// Streams the rows of an NPY file in pieces.
void scan_npy(const std::string& path, std::size_t piece_bytes,
              const std::function<void(std::span<const Point>)>& visit) {
    const detail::NpyLayout layout = detail::npy_layout(head_of(detail::FileHandle(path), kHeadBytes), path);
    scan_records(
        path, {layout.data_offset, layout.row_bytes(), layout.rows}, piece_bytes,
        [&](const char* rows, std::size_t n, std::uint64_t first) { return detail::npy_rows(rows, n, layout, path, first); },
        [&](std::uint64_t held) { return detail::npy_truncated(layout, held); }, visit);
}

// Streams the point records of a LAS file in pieces.
void scan_las(const std::string& path, std::size_t piece_bytes,
              const std::function<void(std::span<const Point>)>& visit) {
    const detail::LasLayout layout = detail::las_layout(head_of(detail::FileHandle(path), kLasHeadBytes), path);
    scan_records(
        path, {layout.offset, layout.stride, layout.count}, piece_bytes,
        [&](const char* records, std::size_t n, std::uint64_t first) {
            return detail::las_records(records, n, layout, path, first);
        },
        [&](std::uint64_t held) { return detail::las_truncated(layout, held); }, visit);
}

// Reads a file whole and hands it over in pieces of a million points.
void scan_whole(const std::string& path, const std::function<void(std::span<const Point>)>& visit) {
    const std::vector<Point> points = read_point_file(path);
    const std::span<const Point> all(points);
    for (std::size_t at = 0; at < all.size(); at += std::size_t{1} << 20)
        visit(all.subspan(at, std::min(all.size() - at, std::size_t{1} << 20)));
}

// The vertex records of a binary PLY file with no list property, else nothing.
std::optional<detail::PlyRecords> ply_records_of(const std::string& path) {
    const std::uint64_t size = detail::regular_file_size(path);
    if (size == 0) return std::nullopt;  // a pipe: read whole
    const detail::FileHandle file(path);
    return detail::ply_fixed_records(head_of(file, kPlyHeadBytes), size, path);
}

// The end of the last whole line in text (0 if none): just past its last '\n'.
std::size_t whole_lines(std::string_view text) {
    const std::size_t last = text.find_last_of('\n');
    return last == std::string_view::npos ? 0 : last + 1;
}

// Hands the file from offset on to take() in pieces of about piece_bytes that
// end at line breaks (the last piece: at the end of the file), until take() says stop.
template <class Take>
void for_each_line_piece(const detail::FileHandle& file, std::uint64_t offset, std::size_t piece_bytes, Take take) {
    std::string buffer;
    for (;;) {
        const std::size_t kept = buffer.size();
        buffer.resize(kept + piece_bytes);
        const std::size_t got = file.read_at(offset, buffer.data() + kept, piece_bytes);
        offset += got;
        buffer.resize(kept + got);
        const bool at_end = got == 0;
        const std::size_t cut = at_end ? buffer.size() : whole_lines(buffer);
        if (cut == 0 && !at_end) continue;  // a line longer than a piece: read on
        if (cut > 0 && !take(std::string_view(buffer).substr(0, cut))) return;
        if (at_end) return;
        buffer.erase(0, cut);
    }
}

// Streams the vertex lines of an ascii PLY file in pieces of whole lines.
void scan_ply_ascii(const std::string& path, std::string_view head, std::size_t piece_bytes,
                    const std::function<void(std::span<const Point>)>& visit) {
    detail::PlyAsciiPieces pieces(head, path);
    for_each_line_piece(detail::FileHandle(path), pieces.body_offset(), piece_bytes, [&](std::string_view text) {
        const std::vector<Point> points = pieces.parse(text);
        if (!points.empty()) visit(points);
        return !pieces.done();
    });
    pieces.finish();
}

// Streams the vertex records of a binary PLY file (lists only after the
// vertices: those elements are walked after them) or the vertex lines of an
// ascii one in pieces; reads others whole (lists in or before the vertices:
// the records have no fixed place; pipes; headers over a megabyte).
void scan_ply(const std::string& path, std::size_t piece_bytes,
              const std::function<void(std::span<const Point>)>& visit) {
    const std::uint64_t size = detail::regular_file_size(path);
    if (size == 0) return scan_whole(path, visit);  // a pipe
    const std::string head = head_of(detail::FileHandle(path), kPlyHeadBytes);
    const std::optional<detail::PlyRecords> records = detail::ply_fixed_records(head, size, path);
    if (!records) {
        if (detail::ply_ascii_body(head, path)) return scan_ply_ascii(path, head, piece_bytes, visit);
        return scan_whole(path, visit);
    }
    scan_records(
        path, {records->offset, records->stride, records->count}, piece_bytes,
        [&](const char* bytes, std::size_t n, std::uint64_t first) {
            return detail::ply_records(bytes, n, *records, path, first);
        },
        [](std::uint64_t) { return std::string("the file shrank while it was read"); }, visit);
    if (!records->trailing_error.empty()) throw IoError(path, records->trailing_record, records->trailing_error);
    detail::ply_check_tail(head, path, *records);
}

// Streams the lines of a text file in pieces that end at line breaks.
void scan_text(const std::string& path, std::size_t piece_bytes,
               const std::function<void(std::span<const Point>)>& visit) {
    detail::TextPieces pieces(path);
    for_each_line_piece(detail::FileHandle(path), 0, piece_bytes, [&](std::string_view text) {
        const std::vector<Point> points = pieces.parse(text);
        if (!points.empty()) visit(points);
        return true;
    });
    pieces.finish();
}

// The format of a file from its first bytes and its name.
InputFormat format_of(const std::string& path) {
    const detail::FileHandle file(path);
    return detect_input_format(head_of(file, 8), path);
}

// The point count the header of a file gives (NPY, LAS, binary PLY without
// lists), or nothing (text, other PLY).
std::optional<std::uint64_t> header_count(const std::string& path) {
    switch (format_of(path)) {
        case InputFormat::npy: return detail::npy_layout(head_of(detail::FileHandle(path), kHeadBytes), path).rows;
        case InputFormat::las: return detail::las_layout(head_of(detail::FileHandle(path), kLasHeadBytes), path).count;
        case InputFormat::ply:
            if (const std::optional<detail::PlyRecords> records = ply_records_of(path)) return records->count;
            return std::nullopt;
        case InputFormat::text: return std::nullopt;
    }
    return std::nullopt;
}

// Streams records [begin, end) of an NPY, LAS or binary PLY file in pieces.
void scan_file_records(const std::string& path, std::uint64_t begin, std::uint64_t end, std::size_t piece_bytes,
                       const std::function<void(std::span<const Point>)>& visit) {
    const detail::FileHandle file(path);
    switch (format_of(path)) {
        case InputFormat::npy: {
            const detail::NpyLayout layout = detail::npy_layout(head_of(file, kHeadBytes), path);
            scan_record_range(
                path, {layout.data_offset, layout.row_bytes(), layout.rows}, begin, end, piece_bytes,
                [&](const char* rows, std::size_t n, std::uint64_t first) {
                    return detail::npy_rows(rows, n, layout, path, first);
                },
                [&](std::uint64_t held) { return detail::npy_truncated(layout, held); }, visit);
            return;
        }
        case InputFormat::las: {
            const detail::LasLayout layout = detail::las_layout(head_of(file, kLasHeadBytes), path);
            scan_record_range(
                path, {layout.offset, layout.stride, layout.count}, begin, end, piece_bytes,
                [&](const char* records, std::size_t n, std::uint64_t first) {
                    return detail::las_records(records, n, layout, path, first);
                },
                [&](std::uint64_t held) { return detail::las_truncated(layout, held); }, visit);
            return;
        }
        default: break;
    }
    const std::string head = head_of(file, kPlyHeadBytes);
    const std::optional<detail::PlyRecords> records = detail::ply_fixed_records(head, detail::regular_file_size(path), path);
    if (!records) throw IoError(path, 0, "cannot be read by record number");
    scan_record_range(
        path, {records->offset, records->stride, records->count}, begin, end, piece_bytes,
        [&](const char* bytes, std::size_t n, std::uint64_t first) { return detail::ply_records(bytes, n, *records, path, first); },
        [](std::uint64_t) { return std::string("the file shrank while it was read"); }, visit);
    if (end < records->count || (begin == end && records->count > 0)) return;
    if (!records->trailing_error.empty()) throw IoError(path, records->trailing_record, records->trailing_error);
    detail::ply_check_tail(head, path, *records);
}

// The text of a NUL-terminated string field (or all of it).
std::string c_string(std::string_view bytes) { return std::string(bytes.substr(0, bytes.find('\0'))); }

// The CRS one LAS record names: the WKT of 2112, "EPSG:N" from the GeoTIFF keys of 34735; "" for others.
std::string las_record_crs(std::string_view user, std::uint16_t record, std::string_view body) {
    if (c_string(user) != "LASF_Projection") return "";
    if (record == 2112) return c_string(body);
    if (record != 34735 || body.size() < 8) return "";
    const auto word = [&](std::size_t k) { return detail::load_le<std::uint16_t>(body.data() + 2 * k); };
    const std::size_t keys = std::min<std::size_t>(word(3), body.size() / 8 - 1);
    std::uint16_t projected = 0, geographic = 0;
    for (std::size_t k = 1; k <= keys; ++k) {
        const std::uint16_t id = word(4 * k), location = word(4 * k + 1), value = word(4 * k + 3);
        if (location != 0 || value == 0 || value == 32767) continue;  // stored elsewhere, or user-defined
        if (id == 3072) projected = value;
        if (id == 2048) geographic = value;
    }
    const std::uint16_t code = projected ? projected : geographic;
    return code ? "EPSG:" + std::to_string(code) : "";
}

// The CRS a LAS file's VLRs (and LAS 1.4 EVLRs) name; the WKT record wins over the GeoTIFF keys.
std::string las_crs(const std::string& path) {
    const detail::FileHandle file(path);
    const std::string head = head_of(file, kLasHeadBytes);
    detail::las_layout(head, path);  // the header checks
    std::string wkt, keys;
    const auto take = [&](std::string_view user, std::uint16_t record, std::string_view body) {
        std::string& into = record == 2112 ? wkt : keys;
        if (into.empty()) into = las_record_crs(user, record, body);
    };
    const auto header_size = detail::load_le<std::uint16_t>(head.data() + 94);
    const auto vlrs = detail::load_le<std::uint32_t>(head.data() + 100);
    std::size_t at = header_size;
    for (std::uint32_t k = 0; k < vlrs && at + 54 <= head.size(); ++k) {
        const std::size_t length = detail::load_le<std::uint16_t>(head.data() + at + 20);
        if (at + 54 + length > head.size()) break;
        take(std::string_view(head).substr(at + 2, 16), detail::load_le<std::uint16_t>(head.data() + at + 18),
             std::string_view(head).substr(at + 54, length));
        at += 54 + length;
    }
    if (head.size() >= 247 && static_cast<unsigned char>(head[25]) >= 4) {
        std::uint64_t evlr = detail::load_le<std::uint64_t>(head.data() + 235);
        const auto count = detail::load_le<std::uint32_t>(head.data() + 243);
        for (std::uint32_t k = 0; k < count && evlr > 0; ++k) {
            char fields[60];
            if (file.read_at(evlr, fields, sizeof fields) < sizeof fields) break;
            const std::uint64_t length = detail::load_le<std::uint64_t>(fields + 20);
            const auto record = detail::load_le<std::uint16_t>(fields + 18);
            if (length <= (std::uint64_t{1} << 20) && (record == 2112 || record == 34735)) {
                std::string body(static_cast<std::size_t>(length), '\0');
                body.resize(file.read_at(evlr + 60, body.data(), body.size()));
                take(std::string_view(fields + 2, 16), record, body);
            }
            evlr += 60 + length;
        }
    }
    return wkt.empty() ? keys : wkt;
}

// The text of a PLY header's "comment crs TEXT" line, "" when it has none.
std::string ply_crs(const std::string& path) {
    const std::string head = head_of(detail::FileHandle(path), kPlyHeadBytes);
    const std::size_t end = head.find("\nend_header");
    for (std::size_t at = 0; at < std::min(end, head.size());) {
        const std::size_t next = std::min(head.find('\n', at), head.size());
        std::string_view line = std::string_view(head).substr(at, next - at);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.starts_with("comment crs ")) return std::string(line.substr(12));
        at = next + 1;
    }
    return "";
}

}  // namespace

std::string inputs_crs(const std::vector<std::string>& paths) {
    std::string crs, named_by;
    for (const std::string& path : paths) {
        const InputFormat format = format_of(path);
        const std::string here = format == InputFormat::las ? las_crs(path) : format == InputFormat::ply ? ply_crs(path) : "";
        if (here.empty()) continue;
        if (!crs.empty() && here != crs)
            throw IoError(path, 0, "names another CRS than " + named_by + " (" + here + " and " + crs +
                                       "); give the one to write with --crs");
        crs = here;
        named_by = path;
    }
    return crs;
}

PointStream::PointStream(std::vector<std::string> paths, std::size_t piece_bytes)
    : paths_(std::move(paths)), piece_bytes_(std::max<std::size_t>(piece_bytes, 64)) {}

void PointStream::scan(const std::function<void(std::span<const Point>)>& visit) const {
    for (const std::string& path : paths_) {
        switch (format_of(path)) {
            case InputFormat::npy: scan_npy(path, piece_bytes_, visit); break;
            case InputFormat::text: scan_text(path, piece_bytes_, visit); break;
            case InputFormat::las: scan_las(path, piece_bytes_, visit); break;
            case InputFormat::ply: scan_ply(path, piece_bytes_, visit); break;
            default: scan_whole(path, visit); break;
        }
    }
}

std::optional<std::vector<std::uint64_t>> PointStream::record_counts() const {
    std::vector<std::uint64_t> counts;
    for (const std::string& path : paths_) {
        try {
            if (detail::regular_file_size(path) == 0) return std::nullopt;
            const std::optional<std::uint64_t> count = header_count(path);
            if (!count) return std::nullopt;
            counts.push_back(*count);
        } catch (const IoError&) {
            return std::nullopt;  // scan() reports it
        }
    }
    return counts;
}

void PointStream::scan_records(std::uint64_t first, std::uint64_t last,
                               const std::function<void(std::span<const Point>)>& visit) const {
    const std::optional<std::vector<std::uint64_t>> counts = record_counts();
    if (!counts) throw std::logic_error("PointStream::scan_records: a file has no record count in its header");
    std::uint64_t file_first = 0;  // the sequence's record number of the file's first record
    for (std::size_t k = 0; k < paths_.size(); ++k) {
        const std::uint64_t n = (*counts)[k];
        const std::uint64_t begin = std::clamp(first, file_first, file_first + n) - file_first;
        const std::uint64_t end = std::clamp(last, file_first, file_first + n) - file_first;
        const bool touches = begin < end || (n == 0 && first <= file_first && file_first < last);
        if (touches) scan_file_records(paths_[k], begin, end, piece_bytes_, visit);
        file_first += n;
    }
}

std::uint64_t PointStream::estimated_points() const {
    std::uint64_t total = 0;
    for (const std::string& path : paths_) {
        const std::uint64_t size = detail::regular_file_size(path);
        if (size == 0) continue;  // pipes and unreadable paths: the reader reports them
        try {
            if (const std::optional<std::uint64_t> count = header_count(path)) {
                total += *count;
                continue;
            }
        } catch (const IoError&) {
            // a broken header: the reader reports it
        }
        total += size / kTextBytesPerPoint;
    }
    return total;
}

}  // namespace peel::io
