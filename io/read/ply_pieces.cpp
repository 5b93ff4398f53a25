// Reading PLY in pieces, for the chunked reader (read/point_stream.cpp): the
// vertex records of a binary file whose elements before them have one record
// size, and an ascii body walked piece by piece. Errors are those of the
// whole-file reader (ply_reader.cpp); both share read/ply_format.hpp.
#include "read/ply_pieces.hpp"

#include <algorithm>

#include "peel/io/error.hpp"
#include "read/binary.hpp"
#include "read/file_data.hpp"
#include "read/ply_format.hpp"

namespace peel::io::detail {

using ply::AsciiBody;
using ply::Element;
using ply::Encoding;
using ply::Header;
using ply::Property;
using ply::Scalar;
using ply::VertexColumns;
using ply::fixed_offset_of;
using ply::load_scalar;
using ply::parse_header;
using ply::size_of;
using ply::truncated_message;
using ply::vertex_columns;


std::optional<PlyRecords> ply_fixed_records(std::string_view head, std::uint64_t file_size, const std::string& name) {
    if (head.find("end_header") == std::string_view::npos) return std::nullopt;
    const Header h = parse_header(head, name);
    const VertexColumns c = vertex_columns(h, name);
    if (h.encoding == Encoding::ascii) return std::nullopt;
    for (std::size_t k = 0; k <= c.element; ++k)
        if (!h.elements[k].fixed_size()) return std::nullopt;
    PlyRecords r;
    r.big = h.encoding == Encoding::big;
    std::uint64_t pos = h.body;
    for (std::size_t k = 0; k < h.elements.size(); ++k) {
        const Element& e = h.elements[k];
        if (!e.fixed_size()) {  // after the vertices: walked by ply_check_tail, unless an error comes first
            if (r.trailing_error.empty()) {
                r.tail_lists = true;
                r.tail_element = k;
                r.tail_offset = pos;
            }
            break;
        }
        const std::size_t size = *e.fixed_size();
        const std::uint64_t available = file_size > pos ? file_size - pos : 0;
        const bool short_of = size > 0 && e.count > available / size;
        const std::uint64_t record = short_of ? available / size + 1 : 0;
        if (k == c.element) {
            if (short_of) throw IoError(name, record, truncated_message(e, record));
            r.offset = pos;
            r.stride = size;
            r.count = e.count;
            r.x = fixed_offset_of(e, c.x);
            r.y = fixed_offset_of(e, c.y);
            r.x_type = static_cast<unsigned char>(e.props[c.x].type);
            r.y_type = static_cast<unsigned char>(e.props[c.y].type);
        } else if (short_of) {
            if (k < c.element) throw IoError(name, record, truncated_message(e, record));
            if (r.trailing_error.empty()) {
                r.trailing_error = truncated_message(e, record);
                r.trailing_record = record;
            }
        }
        pos += e.count * size;
    }
    return r;
}

bool ply_ascii_body(std::string_view head, const std::string& name) {
    if (head.find("end_header") == std::string_view::npos) return false;
    return parse_header(head, name).encoding == Encoding::ascii;
}

// Where the walk stands between pieces.
struct PlyAsciiPieces::State {
    Header header;
    VertexColumns columns;
    std::size_t element = 0;
    std::uint64_t record = 0;
    std::size_t line = 0;
};

PlyAsciiPieces::PlyAsciiPieces(std::string_view head, std::string name) : name_(std::move(name)) {
    Header h = parse_header(head, name_);
    const VertexColumns c = vertex_columns(h, name_);
    if (h.encoding != Encoding::ascii) throw IoError(name_, 0, "PlyAsciiPieces: not an ascii PLY file");
    state_ = std::make_unique<State>(State{std::move(h), c, 0, 0, 0});
    state_->line = state_->header.body_line;
}

PlyAsciiPieces::~PlyAsciiPieces() = default;

std::size_t PlyAsciiPieces::body_offset() const { return state_->header.body; }

std::vector<Point> PlyAsciiPieces::parse(std::string_view piece) {
    std::vector<Point> points;
    AsciiBody body(piece, 0, state_->line, name_);
    body.walk(state_->header, state_->columns, state_->element, state_->record, points);
    state_->line = body.line();
    return points;
}

bool PlyAsciiPieces::done() const { return state_->element >= state_->header.elements.size(); }

void PlyAsciiPieces::finish() const {
    if (done()) return;
    AsciiBody body({}, 0, state_->line, name_);
    body.truncated_after(state_->header.elements[state_->element], state_->record);
}

void PlyAsciiPieces::resume(std::uint64_t records_before, std::size_t lines_before) {
    State& st = *state_;
    st.element = 0;
    st.record = records_before;
    while (st.element < st.header.elements.size() && st.record >= st.header.elements[st.element].count) {
        st.record -= st.header.elements[st.element].count;
        ++st.element;
    }
    if (st.element == st.header.elements.size()) st.record = 0;
    st.line = lines_before;
}

std::size_t PlyAsciiPieces::body_line() const { return state_->header.body_line; }

std::uint64_t PlyAsciiPieces::vertices_among(std::uint64_t first, std::uint64_t count) const {
    std::uint64_t vertex_first = 0;
    for (std::size_t e = 0; e < state_->columns.element; ++e) vertex_first += state_->header.elements[e].count;
    const std::uint64_t vertex_last = vertex_first + state_->header.elements[state_->columns.element].count;
    const std::uint64_t lo = std::max(first, vertex_first), hi = std::min(first + count, vertex_last);
    return hi > lo ? hi - lo : 0;
}

namespace {

// A file read from an offset on through a buffer, for records of any length.
class FileCursor {
public:
    FileCursor(const std::string& path, std::uint64_t offset)
        : file_(path), file_path_(path), size_(regular_file_size(path)), next_(offset) {}

    // Bytes from the current position to the end of the file.
    std::uint64_t left() const { return size_ > position() ? size_ - position() : 0; }
    // The next n bytes (n <= left()), read in if needed.
    const char* fetch(std::size_t n) {
        if (end_ - at_ < n) {
            buffer_.erase(0, at_);
            end_ -= at_;
            at_ = 0;
            const std::size_t want = std::max(n - end_, kPiece);
            buffer_.resize(end_ + want);
            const std::size_t got = file_.read_at(next_, buffer_.data() + end_, want);
            end_ += got;
            next_ += got;
            buffer_.resize(end_);
            if (end_ - at_ < n) throw IoError(file_path_, 0, "the file shrank while it was read");
        }
        return buffer_.data() + at_;
    }
    // Steps over n bytes (n <= left()).
    void skip(std::uint64_t n) {
        if (end_ - at_ >= n) {
            at_ += static_cast<std::size_t>(n);
            return;
        }
        next_ += n - (end_ - at_);
        buffer_.clear();
        at_ = 0;
        end_ = 0;
    }

private:
    static constexpr std::size_t kPiece = std::size_t{1} << 22;
    std::uint64_t position() const { return next_ - (end_ - at_); }

    FileHandle file_;
    std::string file_path_;
    std::uint64_t size_;
    std::uint64_t next_;  // file offset of buffer_'s end
    std::string buffer_;
    std::size_t at_ = 0, end_ = 0;
};

// Steps over one record (1-based number record) of e with lists; throws as BinaryBody::record_end.
void skip_record(FileCursor& in, const Element& e, std::uint64_t record, bool big, const std::string& name) {
    for (const Property& p : e.props) {
        const std::size_t count_size = p.list ? size_of(p.count_type) : size_of(p.type);
        if (in.left() < count_size) throw IoError(name, record, truncated_message(e, record));
        if (!p.list) {
            in.skip(count_size);
            continue;
        }
        const double n = load_scalar(in.fetch(count_size), p.count_type, big);
        if (n < 0)
            throw IoError(name, record, e.name + " " + std::to_string(record) + ": list " + p.name + " has a negative length");
        in.skip(count_size);
        const auto bytes = static_cast<std::uint64_t>(n) * size_of(p.type);
        if (in.left() < bytes) throw IoError(name, record, truncated_message(e, record));
        in.skip(bytes);
    }
}

}  // namespace

void ply_check_tail(std::string_view head, const std::string& path, const PlyRecords& records) {
    if (!records.tail_lists) return;
    const Header h = parse_header(head, path);
    FileCursor in(path, records.tail_offset);
    for (std::size_t k = records.tail_element; k < h.elements.size(); ++k) {
        const Element& e = h.elements[k];
        if (const auto size = e.fixed_size()) {
            if (*size > 0 && e.count > in.left() / *size) throw IoError(path, in.left() / *size + 1, truncated_message(e, in.left() / *size + 1));
            in.skip(e.count * *size);
            continue;
        }
        for (std::uint64_t r = 1; r <= e.count; ++r) skip_record(in, e, r, records.big, path);
    }
}

std::vector<Point> ply_records(const char* base, std::size_t count, const PlyRecords& r, const std::string& name,
                               std::uint64_t first_record) {
    const auto tx = static_cast<Scalar>(r.x_type), ty = static_cast<Scalar>(r.y_type);
    std::vector<Point> points = point_buffer(count);
    const auto point_at = [&](std::size_t i) {
        const char* rec = base + i * r.stride;
        return Point{load_scalar(rec + r.x, tx, r.big), load_scalar(rec + r.y, ty, r.big)};
    };
    fill_points(points, point_at, name, "vertex", first_record);
    return points;
}

}  // namespace peel::io::detail
