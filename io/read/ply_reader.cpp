// Reader for PLY files read whole: the x and y properties of the `vertex`
// element; every other property and element is skipped (lists included), in
// all three encodings. The grammar is shared with the reader in pieces (read/ply_format.hpp).
#include "peel/io/ply_reader.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <optional>

#include "peel/io/error.hpp"
#include "read/binary.hpp"
#include "read/file_data.hpp"
#include "read/ply_format.hpp"

namespace peel::io {
namespace {

using detail::ply::AsciiBody;
using detail::ply::Element;
using detail::ply::Encoding;
using detail::ply::Header;
using detail::ply::Property;
using detail::ply::Scalar;
using detail::ply::VertexColumns;
using detail::ply::fixed_offset_of;
using detail::ply::load_scalar;
using detail::ply::size_of;
using detail::ply::truncated_message;

// ------------------------------------------------------------------ binary

// Walks the binary body element by element.
class BinaryBody {
public:
    BinaryBody(std::string_view data, const Header& h, const std::string& name)
        : data_(data), pos_(h.body), big_(h.encoding == Encoding::big), name_(name) {}

    // Steps over every record of an element; throws when the data ends inside one.
    void skip(const Element& e) {
        if (const auto size = e.fixed_size()) return skip_fixed(e, *size);
        for (std::uint64_t r = 0; r < e.count; ++r) pos_ = record_end(e, pos_, r + 1);
    }

    // Reads x, y of every vertex record.
    std::vector<Point> vertices(const Element& e, const VertexColumns& c) {
        if (const auto size = e.fixed_size()) return fixed_vertices(e, c, *size);
        return variable_vertices(e, c);
    }

private:
    // Records of one size: checked against the file size first, then decoded in parallel.
    std::vector<Point> fixed_vertices(const Element& e, const VertexColumns& c, std::size_t size) {
        const Scalar tx = e.props[c.x].type, ty = e.props[c.y].type;
        const std::size_t base = pos_, ox = fixed_offset_of(e, c.x), oy = fixed_offset_of(e, c.y);
        skip_fixed(e, size);  // the size check comes before the allocation
        std::vector<Point> points = detail::point_buffer(e.count);
        const auto point_at = [&](std::size_t i) {
            const char* rec = data_.data() + base + i * size;
            return Point{load_scalar(rec + ox, tx, big_), load_scalar(rec + oy, ty, big_)};
        };
        detail::fill_points(points, point_at, name_, "vertex");
        return points;
    }

    // Records with lists: walked one after the other.
    std::vector<Point> variable_vertices(const Element& e, const VertexColumns& c) {
        const Scalar tx = e.props[c.x].type, ty = e.props[c.y].type;
        std::vector<Point> points;
        points.reserve(std::min<std::uint64_t>(e.count, (data_.size() - pos_) / min_record_size(e)));
        for (std::size_t i = 0; i < e.count; ++i) {
            const std::size_t end = record_end(e, pos_, i + 1);
            const char* rec = data_.data() + pos_;
            const Point p{load_scalar(rec + offset_of(e, c.x, rec), tx, big_),
                          load_scalar(rec + offset_of(e, c.y, rec), ty, big_)};
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw detail::not_finite_error(name_, "vertex", i + 1, p);
            points.push_back(p);
            pos_ = end;
        }
        return points;
    }

    // Throws the truncation error for a record (1-based) of e.
    [[noreturn]] void truncated(const Element& e, std::uint64_t record) {
        throw IoError(name_, record, truncated_message(e, record));
    }
    // Bytes of the shortest possible record (every list empty).
    static std::size_t min_record_size(const Element& e) {
        std::size_t size = 0;
        for (const Property& p : e.props) size += p.list ? size_of(p.count_type) : size_of(p.type);
        return size;
    }
    // Steps over count records of size bytes; throws when the file is shorter.
    void skip_fixed(const Element& e, std::size_t size) {
        const std::size_t available = data_.size() - pos_;
        if (size > 0 && e.count > available / size) truncated(e, available / size + 1);
        pos_ += e.count * size;
    }
    // Offset of property k within the record at rec (lists before it are read from rec).
    std::size_t offset_of(const Element& e, std::size_t k, const char* rec) const {
        std::size_t off = 0;
        for (std::size_t i = 0; i < k; ++i) {
            const Property& p = e.props[i];
            if (!p.list) off += size_of(p.type);
            else off += size_of(p.count_type) + list_length(p, rec + off) * size_of(p.type);
        }
        return off;
    }
    // The item count of a list property stored at at.
    std::uint64_t list_length(const Property& p, const char* at) const {
        const double n = load_scalar(at, p.count_type, big_);
        return n < 0 ? 0 : static_cast<std::uint64_t>(n);
    }
    // Offset just past the record (1-based number record) of e starting at pos.
    std::size_t record_end(const Element& e, std::size_t pos, std::uint64_t record) {
        for (const Property& p : e.props) {
            const std::size_t count_size = p.list ? size_of(p.count_type) : size_of(p.type);
            if (data_.size() - pos < count_size) truncated(e, record);
            if (!p.list) {
                pos += count_size;
                continue;
            }
            const double n = load_scalar(data_.data() + pos, p.count_type, big_);
            if (n < 0)
                throw IoError(name_, record, e.name + " " + std::to_string(record) + ": list " + p.name +
                                                 " has a negative length");
            pos += count_size;
            const auto bytes = static_cast<std::uint64_t>(n) * size_of(p.type);
            if (data_.size() - pos < bytes) truncated(e, record);
            pos += bytes;
        }
        return pos;
    }

    std::string_view data_;
    std::size_t pos_;
    bool big_;
    const std::string& name_;
};

// Parses a binary body: elements before and after the vertex element are walked, so a truncated one is found.
std::vector<Point> parse_binary(std::string_view data, const Header& h, const VertexColumns& c,
                                const std::string& name) {
    BinaryBody body(data, h, name);
    std::vector<Point> points;
    for (std::size_t e = 0; e < h.elements.size(); ++e) {
        if (e == c.element) points = body.vertices(h.elements[e], c);
        else body.skip(h.elements[e]);
    }
    return points;
}

// ------------------------------------------------------------------ ascii

// Ascii bodies at least this long are parsed in chunks of about this size, in parallel.
constexpr std::size_t kAsciiParallelMin = std::size_t{1} << 20;
constexpr std::size_t kAsciiChunk = std::size_t{1} << 20;

// Reads the vertex records of a whole ascii body at the place body stands; a
// large body in chunks in parallel. body is moved past the records.
class AsciiVertices {
public:
    AsciiVertices(std::string_view data, AsciiBody& body, const std::string& name)
        : data_(data), body_(body), name_(name) {}

    // Reads x, y of every vertex record of e.
    std::vector<Point> read(const Element& e, const VertexColumns& c) {
        const std::size_t left = body_.pos() < data_.size() ? data_.size() - body_.pos() : 0;
        if (left >= kAsciiParallelMin) {
            if (auto points = in_chunks(e, c)) return std::move(*points);
        }
        std::vector<Point> points;
        points.reserve(std::min<std::uint64_t>(e.count, left / 4 + 1));  // a line holds >= 4 bytes, or ends the file
        std::string_view line;
        for (std::uint64_t r = 1; r <= e.count; ++r) {
            if (!body_.next(line)) body_.truncated(e, r);
            points.push_back(body_.vertex(e, c, line, r));
        }
        return points;
    }

private:
    // A piece of the body cut at a line boundary: its lines and non-blank lines.
    struct Chunk {
        std::size_t begin = 0, end = 0;
        std::size_t lines = 0, records = 0;
        std::size_t lines_before = 0, records_before = 0;
    };

    // Cuts the rest of the data into chunks of about kAsciiChunk bytes ending after a LF.
    std::vector<Chunk> cut_chunks() const {
        std::vector<Chunk> chunks;
        for (std::size_t begin = body_.pos(); begin < data_.size();) {
            std::size_t end = data_.find('\n', std::min(begin + kAsciiChunk, data_.size()) - 1);
            end = end == std::string_view::npos ? data_.size() : end + 1;
            chunks.push_back({begin, end});
            begin = end;
        }
        return chunks;
    }

    // Counts lines and records per chunk in parallel and places the chunks.
    void count_chunks(std::vector<Chunk>& chunks) const {
        std::size_t lines_before = body_.line();
        tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t i) {
            AsciiBody body(data_.substr(0, chunks[i].end), chunks[i].begin, 0, name_);
            std::string_view line;
            while (body.next(line)) ++chunks[i].records;
            chunks[i].lines = body.line();
        });
        std::size_t records = 0;
        for (Chunk& chunk : chunks) {
            chunk.lines_before = lines_before;
            chunk.records_before = records;
            lines_before += chunk.lines;
            records += chunk.records;
        }
    }

    // Parses the vertex lines chunk by chunk in parallel; none when the file holds
    // too few lines (the sequential parse then reports where it ends).
    std::optional<std::vector<Point>> in_chunks(const Element& e, const VertexColumns& c) {
        std::vector<Chunk> chunks = cut_chunks();
        count_chunks(chunks);
        if (chunks.back().records_before + chunks.back().records < e.count) return std::nullopt;
        std::size_t used = 0;
        while (chunks[used].records_before + chunks[used].records < e.count) ++used;
        std::vector<Point> points = detail::point_buffer(e.count);
        std::vector<std::exception_ptr> errors(used + 1);
        tbb::parallel_for(std::size_t{0}, used + 1, [&](std::size_t i) {
            const Chunk& chunk = chunks[i];
            AsciiBody body(data_.substr(0, chunk.end), chunk.begin, chunk.lines_before, name_);
            const std::size_t n = std::min<std::size_t>(chunk.records, e.count - chunk.records_before);
            std::string_view line;
            try {
                for (std::size_t r = 0; r < n && body.next(line); ++r)
                    points[chunk.records_before + r] = body.vertex(e, c, line, chunk.records_before + r + 1);
            } catch (...) {
                errors[i] = std::current_exception();
            }
            if (i == used) body_.resume_at(body.pos(), body.line());
        });
        for (const std::exception_ptr& error : errors)
            if (error) std::rethrow_exception(error);
        return points;
    }

    std::string_view data_;
    AsciiBody& body_;
    const std::string& name_;
};

// Parses an ascii body.
std::vector<Point> parse_ascii(std::string_view data, const Header& h, const VertexColumns& c,
                               const std::string& name) {
    AsciiBody body(data, h, name);
    std::vector<Point> points;
    for (std::size_t e = 0; e < h.elements.size(); ++e) {
        if (e == c.element) points = AsciiVertices(data, body, name).read(h.elements[e], c);
        else body.skip(h.elements[e]);
    }
    return points;
}

}  // namespace

// Header, then the body in its encoding.
std::vector<Point> parse_ply_points(std::string_view data, const std::string& name) {
    const Header h = detail::ply::parse_header(data, name);
    const VertexColumns c = detail::ply::vertex_columns(h, name);
    if (h.encoding == Encoding::ascii) return parse_ascii(data, h, c, name);
    return parse_binary(data, h, c, name);
}

// Maps the file and parses it.
std::vector<Point> read_ply_points(const std::string& path) {
    const detail::FileData file(path);
    return parse_ply_points(file.bytes(), path);
}

}  // namespace peel::io
