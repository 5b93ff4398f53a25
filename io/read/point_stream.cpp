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
constexpr std::uint64_t kNoEnd = std::numeric_limits<std::uint64_t>::max();  // read to the end of the file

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

// Hands the file's bytes [offset, end) to take() in pieces of about
// piece_bytes that end at line breaks (the last piece: at end, or the end of
// the file), until take() says stop.
template <class Take>
void for_each_line_piece(const detail::FileHandle& file, std::uint64_t offset, std::uint64_t end,
                         std::size_t piece_bytes, Take take) {
    std::string buffer;
    for (;;) {
        const std::size_t kept = buffer.size();
        const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(piece_bytes, end - std::min(offset, end)));
        buffer.resize(kept + want);
        const std::size_t got = want ? file.read_at(offset, buffer.data() + kept, want) : 0;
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
    for_each_line_piece(detail::FileHandle(path), pieces.body_offset(), kNoEnd, piece_bytes, [&](std::string_view text) {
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
    for_each_line_piece(detail::FileHandle(path), 0, kNoEnd, piece_bytes, [&](std::string_view text) {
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

// Streams one file as scan() does.
void scan_file(const std::string& path, std::size_t piece_bytes, const std::function<void(std::span<const Point>)>& visit) {
    switch (format_of(path)) {
        case InputFormat::npy: scan_npy(path, piece_bytes, visit); break;
        case InputFormat::text: scan_text(path, piece_bytes, visit); break;
        case InputFormat::las: scan_las(path, piece_bytes, visit); break;
        case InputFormat::ply: scan_ply(path, piece_bytes, visit); break;
        default: scan_whole(path, visit); break;
    }
}

// Where a file's fixed-size records lie (NPY, LAS, binary PLY without lists), else nothing.
std::optional<Records> records_of(const std::string& path) {
    const detail::FileHandle file(path);
    switch (format_of(path)) {
        case InputFormat::npy: {
            const detail::NpyLayout layout = detail::npy_layout(head_of(file, kHeadBytes), path);
            return Records{layout.data_offset, layout.row_bytes(), layout.rows};
        }
        case InputFormat::las: {
            const detail::LasLayout layout = detail::las_layout(head_of(file, kLasHeadBytes), path);
            return Records{layout.offset, layout.stride, layout.count};
        }
        case InputFormat::ply:
            if (const std::optional<detail::PlyRecords> records = ply_records_of(path))
                return Records{records->offset, records->stride, records->count};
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

// The first line start in [at, end) of the file (0 < at < end), else end.
std::uint64_t next_line_start(const detail::FileHandle& file, std::uint64_t at, std::uint64_t end, bool cr_breaks) {
    constexpr std::size_t kWindow = 4096;
    char window[kWindow + 1];  // one byte more: the one after a CR
    for (std::uint64_t from = at - 1; from < end;) {
        const std::size_t got = file.read_at(from, window, sizeof window);
        if (got == 0) return end;
        const std::size_t look = std::min(got, kWindow);
        for (std::size_t i = 0; i < look; ++i) {
            if (window[i] == '\n') return std::min(end, from + i + 1);
            if (!cr_breaks || window[i] != '\r') continue;
            const bool crlf = i + 1 < got && window[i + 1] == '\n';
            return std::min(end, from + i + (crlf ? 2 : 1));
        }
        from += look;
    }
    return end;
}

// The lines ('\n') and records (lines not blank, as an ascii PLY body counts them) of a piece of whole lines.
std::pair<std::uint64_t, std::uint64_t> ply_line_counts(std::string_view piece) {
    std::uint64_t lines = 0, records = 0;
    for (std::size_t at = 0; at < piece.size();) {
        const std::size_t stop = std::min(piece.find('\n', at), piece.size());
        if (piece.substr(at, stop - at).find_first_not_of(" \t\r") != std::string_view::npos) ++records;
        lines += stop < piece.size();
        at = stop + 1;
    }
    return {lines, records};
}

// The first record whose first byte lies at or after byte at of the file.
std::uint64_t record_at_or_after(const Records& r, std::uint64_t at) {
    if (at <= r.offset) return 0;
    return std::min(r.count, (at - r.offset + r.stride - 1) / r.stride);
}

}  // namespace

std::uint64_t line_start_at_or_after(const std::string& path, std::uint64_t at, std::uint64_t begin, std::uint64_t end,
                                     bool cr_breaks) {
    if (at <= begin) return begin;
    if (at >= end) return end;
    return next_line_start(detail::FileHandle(path), at, end, cr_breaks);
}

std::pair<std::uint64_t, std::uint64_t> byte_part(std::uint64_t total, int k, int n) {
    const auto parts = static_cast<std::uint64_t>(n);
    const auto at = [&](int part) {  // total · part / n without overflow
        const auto p = static_cast<std::uint64_t>(part);
        return total / parts * p + total % parts * p / parts;
    };
    return {at(k), at(k + 1)};
}

// One input file as a part holds it.
struct InputPart::File {
    enum class Kind { none, text, ply, records, whole };
    std::string path;
    Kind kind = Kind::none;
    std::uint64_t begin = 0, end = 0;  // text, ply: the part's bytes; records: its records
    bool first = false;                // the part holds the file's first byte (an empty file: its place)
    bool last = false;                 // the part holds the file's last byte
    std::string head;                  // text: the bytes before the body; ply: the header
    std::uint64_t head_lines = 0;      // text: the lines before the body
    std::uint64_t lines = 0, units = 0;                                // count()
    std::uint64_t lines_before = 0, units_before = 0, all_units = 0;  // place()

    // Finds what the part holds of a file of size bytes whose bytes [a, b) are the part's.
    void divide(std::uint64_t size, std::uint64_t a, std::uint64_t b) {
        if (size == 0) {
            kind = Kind::whole;
            return;
        }
        const detail::FileHandle file(path);
        const InputFormat format = format_of(path);
        if (format == InputFormat::text) {
            const detail::TextBody body = detail::text_body_of(file, size);
            head.resize(static_cast<std::size_t>(body.offset));
            head.resize(file.read_at(0, head.data(), head.size()));
            head_lines = body.lines_before;
            kind = Kind::text;
            begin = a <= body.offset ? body.offset : next_line_start(file, a, size, true);
            end = b <= body.offset ? body.offset : b >= size ? size : next_line_start(file, b, size, true);
            return;
        }
        if (const std::optional<Records> records = records_of(path)) {
            kind = Kind::records;
            begin = record_at_or_after(*records, a);
            end = b >= size ? records->count : record_at_or_after(*records, b);
            return;
        }
        kind = Kind::whole;
        if (format != InputFormat::ply) return;
        head = head_of(file, kPlyHeadBytes);
        if (!detail::ply_ascii_body(head, path)) return;
        const std::uint64_t body = detail::PlyAsciiPieces(head, path).body_offset();
        kind = Kind::ply;
        begin = a <= body ? body : next_line_start(file, a, size, false);
        end = b <= body ? body : b >= size ? size : next_line_start(file, b, size, false);
    }

    // Counts the part's lines and units (see InputPart::count).
    void count(std::size_t piece_bytes) {
        if (kind == Kind::records) units = end - begin;
        if (kind == Kind::whole && first)
            scan_file(path, piece_bytes, [&](std::span<const Point> chunk) { units += chunk.size(); });
        if ((kind != Kind::text && kind != Kind::ply) || begin == end) return;
        for_each_line_piece(detail::FileHandle(path), begin, end, piece_bytes, [&](std::string_view text) {
            if (kind == Kind::text) {
                const detail::TextLineCounts counts = detail::count_text_lines(text);
                lines += counts.lines;
                units += counts.data_lines;
            } else {
                const auto [piece_lines, records] = ply_line_counts(text);
                lines += piece_lines;
                units += records;
            }
            return true;
        });
    }

    // The points of the part, once placed.
    std::uint64_t points() const {
        if (kind == Kind::ply) return detail::PlyAsciiPieces(head, path).vertices_among(units_before, units);
        return units;
    }

    // Visits the part's points (see InputPart::scan).
    void scan(std::size_t piece_bytes, const std::function<void(std::span<const Point>)>& visit) const {
        switch (kind) {
            case Kind::none: return;
            case Kind::whole:
                if (first) scan_file(path, piece_bytes, visit);
                return;
            case Kind::records:
                if (begin < end || first) scan_file_records(path, begin, end, piece_bytes, visit);
                return;
            case Kind::text: return scan_text_part(piece_bytes, visit);
            case Kind::ply: return scan_ply_part(piece_bytes, visit);
        }
    }

    // The part's text lines. A file with no point line in any part is read
    // whole by the part holding its end: peel's reading of it says why (or
    // nothing, for an empty one).
    void scan_text_part(std::size_t piece_bytes, const std::function<void(std::span<const Point>)>& visit) const {
        if (all_units == 0) {
            if (last) scan_file(path, piece_bytes, visit);
            return;
        }
        if (begin == end) return;
        detail::TextPieces pieces(path);
        pieces.resume(head, static_cast<std::size_t>(head_lines + lines_before));
        for_each_line_piece(detail::FileHandle(path), begin, end, piece_bytes, [&](std::string_view text) {
            const std::vector<Point> points = pieces.parse(text);
            if (!points.empty()) visit(points);
            return true;
        });
    }

    // The part's ascii PLY lines; the part holding the file's end reports missing records.
    void scan_ply_part(std::size_t piece_bytes, const std::function<void(std::span<const Point>)>& visit) const {
        if (begin == end && !last) return;
        detail::PlyAsciiPieces pieces(head, path);
        pieces.resume(units_before, pieces.body_line() + static_cast<std::size_t>(lines_before));
        if (begin < end && !pieces.done())
            for_each_line_piece(detail::FileHandle(path), begin, end, piece_bytes, [&](std::string_view text) {
                const std::vector<Point> points = pieces.parse(text);
                if (!points.empty()) visit(points);
                return !pieces.done();
            });
        if (last) pieces.finish();
    }
};

InputPart::InputPart(std::vector<std::string> paths, int k, int n, std::size_t piece_bytes)
    : piece_bytes_(std::max<std::size_t>(piece_bytes, 64)) {
    std::vector<std::uint64_t> sizes;
    std::uint64_t total = 0;
    for (const std::string& path : paths) {
        sizes.push_back(detail::regular_file_size(path));
        total += sizes.back();
    }
    const auto range = byte_part(total, k, n);  // a pair, not a structured binding: clang 14 captures none
    const std::uint64_t lo = range.first, hi = range.second;
    const auto holds = [&](std::uint64_t at) { return (lo <= at && at < hi) || (at == total && k == n - 1); };
    std::uint64_t start = 0;
    for (std::size_t f = 0; f < paths.size(); ++f) {
        File& file = files_.emplace_back();
        file.path = std::move(paths[f]);
        const std::uint64_t size = sizes[f];
        file.first = holds(start);
        file.last = size ? holds(start + size - 1) : file.first;
        if (file.first || (lo < start + size && start < hi)) {
            try {
                file.divide(size, std::clamp(lo, start, start + size) - start, std::clamp(hi, start, start + size) - start);
            } catch (const std::exception&) {
                file.kind = File::Kind::whole;  // its reading, by the part holding its first byte, says why
            }
        }
        start += size;
    }
}

InputPart::~InputPart() = default;

std::vector<std::uint64_t> InputPart::count() {
    std::vector<std::uint64_t> counts(2 * files_.size(), 0);
    for (std::size_t f = 0; f < files_.size(); ++f) {
        try {
            files_[f].count(piece_bytes_);
        } catch (const std::exception&) {
            return counts;  // scan() meets the error there
        }
        counts[2 * f] = files_[f].lines;
        counts[2 * f + 1] = files_[f].units;
    }
    return counts;
}

std::uint64_t InputPart::place(std::span<const std::uint64_t> before, std::span<const std::uint64_t> totals) {
    std::uint64_t points = 0;
    for (std::size_t f = 0; f < files_.size(); ++f) {
        File& file = files_[f];
        file.lines_before = before[2 * f];
        file.units_before = before[2 * f + 1];
        file.all_units = totals[2 * f + 1];
        points += file.points();
    }
    return points;
}

void InputPart::scan(const std::function<void(std::span<const Point>)>& visit) const {
    for (const File& file : files_) file.scan(piece_bytes_, visit);
}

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
    for (const std::string& path : paths_) scan_file(path, piece_bytes_, visit);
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
