// Reader for delimited text point files: x and y in the first two columns
// (or in columns named x and y by a header line), one point per line.
#include "peel/io/text_reader.hpp"

#include <fast_float/fast_float.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iterator>
#include <memory>
#include <optional>
#include <system_error>

#include "peel/io/error.hpp"
#include "read/file_data.hpp"
#include "read/text_pieces.hpp"

namespace peel::io {
namespace {

// Longest field quoted verbatim in an error message.
constexpr std::size_t kShownFieldMax = 40;

// Inputs at least this long are parsed in chunks in parallel.
constexpr std::size_t kParallelMin = std::size_t{1} << 20;

// The first lines are looked for in a prefix of the data this long at first.
constexpr std::size_t kHeaderWindow = std::size_t{1} << 16;

// Bytes of a line quoted in the message of a file with no points.
constexpr std::size_t kQuotedLine = 60;

// Chunks are cut at the first line boundary at or after each multiple of this.
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// Where a point's coordinates sit among a line's fields.
struct Columns {
    std::size_t x = 0;
    std::size_t y = 1;
};

// Outcome of reading one field as a number.
enum class NumberKind { finite, not_finite, not_number };

// Throws the error for a line of the named input.
[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& message) {
    throw IoError(name, line, message);
}

// Quotes a field for an error message, shortening a long one.
std::string quoted(std::string_view field) {
    std::string text(1, '"');
    text.append(field.substr(0, kShownFieldMax));
    if (field.size() > kShownFieldMax) text.append("...");
    text.push_back('"');
    return text;
}

// True for the blanks that may surround and separate fields.
bool is_blank(char c) { return c == ' ' || c == '\t'; }

// True for the characters that separate fields explicitly.
bool is_delimiter(char c) { return c == ',' || c == ';'; }

// Reads a whole field as a double; a leading '+' is accepted.
NumberKind read_number(std::string_view field, double& value) {
    const char* first = field.data();
    const char* last = first + field.size();
    // fast_float follows std::from_chars, which rejects a leading '+'.
    if (field.size() > 1 && field[0] == '+' && field[1] != '-') ++first;
    const auto [ptr, ec] = fast_float::from_chars(first, last, value);
    if (ptr != last || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
        return NumberKind::not_number;
    }
    // Newer fast_float flags overflow and underflow as out of range but still
    // stores the rounded value (inf or 0), so the value decides.
    return std::isfinite(value) ? NumberKind::finite : NumberKind::not_finite;
}

// Splits text into lines; LF, CRLF and CR alone each end one line.
// The next CR and LF are found with memchr and kept until passed, so a
// file that never holds one of them costs one search for it.
class LineCursor {
public:
    // Starts at the beginning of data, numbering on from lines_before.
    explicit LineCursor(std::string_view data, std::size_t lines_before = 0)
        : data_(data), next_cr_(data.find('\r')), next_lf_(data.find('\n')), number_(lines_before) {}

    // Moves to the next line (without its ending); false past the end.
    bool next(std::string_view& line) {
        if (pos_ >= data_.size()) return false;
        if (next_cr_ < pos_) next_cr_ = data_.find('\r', pos_);
        if (next_lf_ < pos_) next_lf_ = data_.find('\n', pos_);
        const std::size_t stop = std::min({next_cr_, next_lf_, data_.size()});
        line = data_.substr(pos_, stop - pos_);
        const bool crlf = stop == next_cr_ && next_lf_ == stop + 1;
        pos_ = stop + (crlf ? 2 : 1);
        ++number_;
        return true;
    }

    // 1-based number of the current line.
    std::size_t number() const { return number_; }

    // Offset of the next line (the size once past the end).
    std::size_t offset() const { return std::min(pos_, data_.size()); }

private:
    std::string_view data_;
    std::size_t pos_ = 0;
    std::size_t next_cr_;
    std::size_t next_lf_;
    std::size_t number_;
};

// Splits one line into fields. A separator is a run of blanks holding at
// most one ',' or ';', so "1,,2" has an empty middle field.
class FieldCursor {
public:
    explicit FieldCursor(std::string_view line) : line_(line) { skip_blanks(); }

    // Moves to the next field; false when the line has no more.
    bool next(std::string_view& field) {
        if (pos_ == line_.size() && !after_delimiter_) return false;
        const std::size_t begin = pos_;
        while (pos_ < line_.size() && !is_blank(line_[pos_]) && !is_delimiter(line_[pos_])) ++pos_;
        field = line_.substr(begin, pos_ - begin);
        skip_separator();
        return true;
    }

private:
    // Steps over blanks.
    void skip_blanks() {
        while (pos_ < line_.size() && is_blank(line_[pos_])) ++pos_;
    }

    // Steps over the separator after a field, noting an explicit delimiter.
    void skip_separator() {
        skip_blanks();
        after_delimiter_ = pos_ < line_.size() && is_delimiter(line_[pos_]);
        if (after_delimiter_) {
            ++pos_;
            skip_blanks();
        }
    }

    std::string_view line_;
    std::size_t pos_ = 0;
    bool after_delimiter_ = false;
};

// Number of lines in the text, close enough to reserve room for the points
// (exact unless one text mixes CR-only with other line endings).
std::size_t estimated_lines(std::string_view data) {
    std::size_t lf = 0;
    std::size_t cr = 0;
    for (const char c : data) {  // one pass the compiler vectorizes
        lf += c == '\n';
        cr += c == '\r';
    }
    return std::max(lf, cr) + 1;
}

// Drops a UTF-8 byte order mark from the start of the text.
std::string_view skip_bom(std::string_view data) {
    constexpr std::string_view bom = "\xEF\xBB\xBF";
    return data.substr(0, bom.size()) == bom ? data.substr(bom.size()) : data;
}

// Cuts a '#' comment off the end of a line.
std::string_view strip_comment(std::string_view line) {
    return line.substr(0, line.find('#'));
}

// True when a line holds nothing but blanks.
bool is_blank_line(std::string_view line) {
    return std::all_of(line.begin(), line.end(), is_blank);
}

// Strips optional double quotes and surrounding blanks from a header name.
std::string_view unquote(std::string_view name) {
    while (!name.empty() && is_blank(name.front())) name.remove_prefix(1);
    while (!name.empty() && is_blank(name.back())) name.remove_suffix(1);
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
        return name.substr(1, name.size() - 2);
    }
    return name;
}

// True when a header field names the column given (ASCII letters, in either case).
bool names_column(std::string_view field, std::string_view lower) {
    const std::string_view name = unquote(field);
    if (name.size() != lower.size()) return false;
    for (std::size_t i = 0; i < name.size(); ++i)
        if ((name[i] | 0x20) != lower[i]) return false;
    return true;
}

// The column names a header may give x and y, in the order they are tried.
constexpr std::pair<std::string_view, std::string_view> kCoordinateNames[] = {
    {"x", "y"}, {"lon", "lat"}, {"long", "lat"}, {"lng", "lat"}, {"longitude", "latitude"},
    {"easting", "northing"}, {"east", "north"},
};

// The column of the first field of line that names name; none when no field does.
std::size_t column_named(std::string_view line, std::string_view name) {
    FieldCursor fields(line);
    std::string_view field;
    for (std::size_t i = 0; fields.next(field); ++i)
        if (names_column(field, name)) return i;
    return static_cast<std::size_t>(-1);
}

// The columns a header line names x and y ("x", "lon", "easting" and their
// partners); none when it names no such pair, and then it is no header.
std::optional<Columns> header_columns(std::string_view line) {
    constexpr std::size_t none = static_cast<std::size_t>(-1);
    for (const auto& [x_name, y_name] : kCoordinateNames) {
        const std::size_t x = column_named(line, x_name), y = column_named(line, y_name);
        if (x != none && y != none && x != y) return Columns{x, y};
    }
    return std::nullopt;
}

// Reads one coordinate field; throws unless it is a finite number.
double coordinate(std::string_view field, const std::string& name, std::size_t line) {
    double value = 0.0;
    const NumberKind kind = read_number(field, value);
    if (kind == NumberKind::finite) return value;
    if (kind == NumberKind::not_finite) fail(name, line, "coordinate is not finite: " + quoted(field));
    fail(name, line, "expected a number, got " + quoted(field));
}

// Reads a number that starts at first and ends at a separator or the end of
// the line: its end, or null where the general parse must decide (a '+', a
// value out of range or not finite, a field that goes on).
const char* plain_number(const char* first, const char* last, double& value) {
    const auto [ptr, ec] = fast_float::from_chars(first, last, value);
    if (ec != std::errc() || ptr == first || !std::isfinite(value)) return nullptr;
    if (ptr != last && !is_blank(*ptr) && !is_delimiter(*ptr)) return nullptr;
    return ptr;
}

// The point of a line whose first two fields are plain numbers, read without
// splitting the line into fields; false where data_point must read it. The
// separator between them is FieldCursor's: blanks with at most one delimiter.
bool plain_point(std::string_view text, Point& p) {
    const char *at = text.data(), *last = at + text.size();
    while (at != last && is_blank(*at)) ++at;
    if (!(at = plain_number(at, last, p.x))) return false;
    while (at != last && is_blank(*at)) ++at;
    if (at != last && is_delimiter(*at))
        for (++at; at != last && is_blank(*at);) ++at;
    return at != last && !is_delimiter(*at) && plain_number(at, last, p.y);
}

// Reads the point on a data line; throws IoError when it is malformed.
Point data_point(std::string_view text, Columns cols, const std::string& name, std::size_t line) {
    Point p;
    if (cols.x == 0 && cols.y == 1 && plain_point(text, p)) return p;
    const std::size_t last = std::max(cols.x, cols.y);
    FieldCursor fields(text);
    std::string_view field;
    std::size_t count = 0;
    for (; count <= last && fields.next(field); ++count) {
        if (count == cols.x) p.x = coordinate(field, name, line);
        else if (count == cols.y) p.y = coordinate(field, name, line);
    }
    if (count <= last) {
        const int found = int(cols.x < count) + int(cols.y < count);
        fail(name, line, "expected 2 coordinates, got " + std::to_string(found));
    }
    return p;
}

// Text that starts at a line boundary, and how many lines come before it.
struct Span {
    std::string_view text;
    std::size_t lines_before = 0;
};

// Where the data lines start, after an optional header, and the columns to read.
struct Body {
    std::size_t begin = 0;
    std::size_t lines_before = 0;
    Columns cols;
    bool found = true;    // false: the text holds no content line (no header, no point)
    bool header = false;  // the first content line was a header, consumed
};

// Finds the first content line of text; a header there is consumed and
// names the columns. Unless text is whole, none when that line or the lines
// before it may go on past the end of text.
std::optional<Body> find_body_in(std::string_view text, bool whole) {
    LineCursor lines(text);
    std::string_view line;
    for (std::size_t start = 0; lines.next(line); start = lines.offset()) {
        line = strip_comment(line);
        if (is_blank_line(line)) continue;
        if (!whole && lines.offset() == text.size()) return std::nullopt;
        const std::optional<Columns> named = header_columns(line);
        if (!named) return Body{start, lines.number() - 1, Columns{}};
        return Body{lines.offset(), lines.number(), *named, true, true};
    }
    if (!whole) return std::nullopt;
    return Body{text.size(), lines.number(), Columns{}, false};
}

// A text's first line that is not blank (with header: its first content line, the header),
// cut to kQuotedLine bytes, and its number; 0 for none.
std::pair<std::string, std::size_t> first_written_line(std::string_view text, std::size_t lines_before, bool header) {
    LineCursor lines(text, lines_before);
    std::string_view line;
    while (lines.next(line))
        if (!is_blank_line(header ? strip_comment(line) : line))
            return {std::string(line.substr(0, kQuotedLine)), lines.number()};
    return {"", 0};
}

// Raises the error of a text file that is not empty but holds no point line.
[[noreturn]] void fail_no_points(const std::pair<std::string, std::size_t>& first, bool header,
                                 const std::string& name) {
    if (header) fail(name, first.second, "no points: the header " + quoted(first.first) + " has no point line after it");
    if (first.second == 0) fail(name, 1, "no points: the file holds only blank lines");
    fail(name, first.second, "no points: the file holds only comments and blank lines, the first " + quoted(first.first));
}

// Finds the body in growing prefixes of the data, so that a large file is
// not read through (serially) just to find its first line.
Body find_body(std::string_view data) {
    for (std::size_t size = kHeaderWindow;; size *= 2) {
        if (auto body = find_body_in(data.substr(0, size), size >= data.size())) return *body;
    }
}

// Calls on_line(line, number) for each data line of a span, with its
// comment cut off; blank lines are skipped. Returns the last line's number.
template <class OnLine>
std::size_t for_each_data_line(Span span, OnLine&& on_line) {
    LineCursor lines(span.text, span.lines_before);
    std::string_view line;
    while (lines.next(line)) {
        line = strip_comment(line);
        if (!is_blank_line(line)) on_line(line, lines.number());
    }
    return lines.number();
}

// Writes the points of a span's data lines to out; throws IoError at the
// first malformed line.
template <class Out>
void parse_span(Span span, Columns cols, const std::string& name, Out out) {
    for_each_data_line(span, [&](std::string_view line, std::size_t number) {
        *out++ = data_point(line, cols, name, number);
    });
}

// Parses the body in one go, into a vector reserved by its line count.
std::vector<Point> parse_sequential(std::string_view data, const Body& body, const std::string& name) {
    const std::string_view text = data.substr(body.begin);
    std::vector<Point> points;
    // Growing by doubling costs more in page faults than parsing does.
    points.reserve(estimated_lines(text));
    parse_span({text, body.lines_before}, body.cols, name, std::back_inserter(points));
    return points;
}

// A piece of the body, parsed on its own: its text with the lines before
// it, its own line and point counts, and the points before it.
struct Chunk {
    Span span;
    std::size_t lines = 0;
    std::size_t points = 0;
    std::size_t points_before = 0;
};

// Offset just past the first line break that ends at or after pos (the size if none).
std::size_t boundary_at(std::string_view data, std::size_t pos) {
    const std::size_t stop = data.find_first_of("\r\n", pos - 1);
    if (stop == std::string_view::npos) return data.size();
    const bool crlf = data[stop] == '\r' && stop + 1 < data.size() && data[stop + 1] == '\n';
    return stop + (crlf ? 2 : 1);
}

// Cuts data from begin into chunks ending at the first line boundary at or
// after each multiple of kChunkBytes, so no chunk starts inside a CRLF.
std::vector<Chunk> cut_chunks(std::string_view data, std::size_t begin) {
    std::vector<Chunk> chunks;
    for (std::size_t target = kChunkBytes; begin < data.size(); target += kChunkBytes) {
        if (target <= begin) continue;
        const std::size_t end = target < data.size() ? boundary_at(data, target) : data.size();
        chunks.push_back({{data.substr(begin, end - begin)}});
        begin = end;
    }
    return chunks;
}

// Counts the lines and data lines of each chunk, in parallel.
void count_chunks(std::vector<Chunk>& chunks) {
    tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t i) {
        Chunk& chunk = chunks[i];
        const auto count = [&chunk](std::string_view, std::size_t) { ++chunk.points; };
        chunk.lines = for_each_data_line({chunk.span.text}, count);
    });
}

// Sums up the counts, so each chunk knows the lines and points before it.
void place_chunks(std::vector<Chunk>& chunks, std::size_t lines_before) {
    std::size_t points_before = 0;
    for (Chunk& chunk : chunks) {
        chunk.span.lines_before = lines_before;
        chunk.points_before = points_before;
        lines_before += chunk.lines;
        points_before += chunk.points;
    }
}

// Lowers an atomic index to value unless it is already lower.
void lower_to(std::atomic<std::size_t>& index, std::size_t value) {
    std::size_t seen = index.load();
    while (value < seen && !index.compare_exchange_weak(seen, value)) {}
}

// Parses the chunks in parallel into their places in points; returns the
// error of the first chunk that fails (chunks after it are skipped), if any.
std::exception_ptr parse_chunks(const std::vector<Chunk>& chunks, Columns cols, const std::string& name,
                                std::vector<Point>& points) {
    std::vector<std::exception_ptr> errors(chunks.size());
    std::atomic<std::size_t> first_failed{chunks.size()};
    tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t i) {
        if (i > first_failed.load(std::memory_order_relaxed)) return;
        try {
            parse_span(chunks[i].span, cols, name, points.data() + chunks[i].points_before);
        } catch (...) {
            errors[i] = std::current_exception();
            lower_to(first_failed, i);
        }
    });
    return first_failed < chunks.size() ? errors[first_failed] : nullptr;
}

// Parses the body in chunks in parallel; the points, and the error with its
// line number, are those of the sequential parse.
std::vector<Point> parse_chunked(std::string_view data, const Body& body, const std::string& name) {
    std::vector<Chunk> chunks = cut_chunks(data, body.begin);
    count_chunks(chunks);
    place_chunks(chunks, body.lines_before);
    std::vector<Point> points = detail::point_buffer(chunks.back().points_before + chunks.back().points);
    if (const std::exception_ptr error = parse_chunks(chunks, body.cols, name, points)) {
        std::rethrow_exception(error);
    }
    return points;
}

// Line breaks in text, counted as the line cursor counts them (CRLF, LF or CR).
std::size_t line_breaks(std::string_view text) {
    std::size_t breaks = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '\n') ++breaks;
        else if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) ++breaks;
    }
    return breaks;
}

// Parses a body sequentially or in parallel chunks, by its size.
std::vector<Point> parse_body(std::string_view data, const Body& body, const std::string& name) {
    if (data.size() - body.begin < kParallelMin) return parse_sequential(data, body, name);
    return parse_chunked(data, body, name);
}

}  // namespace

namespace detail {

// Where the next piece starts: its line number and the columns, once the
// first content line (a header or the first point) was seen.
struct TextPieces::State {
    bool at_file_start = true;  // nothing seen yet: the next piece may start with a byte order mark
    bool body_found = false;
    bool header = false;       // the first content line was a header
    bool any_bytes = false;    // some byte after the byte order mark was seen
    bool any_points = false;
    std::pair<std::string, std::size_t> first_line{"", 0};   // the first line not blank, and its number
    std::pair<std::string, std::size_t> header_line{"", 0};  // the header line, and its number
    std::size_t lines_before = 0;
    Columns cols;
};

TextPieces::TextPieces(std::string name) : name_(std::move(name)), state_(std::make_unique<State>()) {}

TextPieces::~TextPieces() = default;

std::vector<Point> TextPieces::parse(std::string_view piece) {
    State& st = *state_;
    if (st.at_file_start && !piece.empty()) {
        piece = skip_bom(piece);
        st.at_file_start = false;
    }
    Body body{0, st.lines_before, st.cols};
    if (!st.body_found) {
        body = *find_body_in(piece, true);
        body.lines_before += st.lines_before;
        st.cols = body.cols;
        st.body_found = body.found;  // not found: only blank and comment lines so far
        st.header = body.header;
        if (st.header) st.header_line = first_written_line(piece, st.lines_before, true);
    }
    if (st.first_line.second == 0) st.first_line = first_written_line(piece, st.lines_before, false);
    std::vector<Point> points = parse_body(piece, body, name_);
    st.lines_before += line_breaks(piece);
    st.any_bytes = st.any_bytes || !piece.empty();
    st.any_points = st.any_points || !points.empty();
    return points;
}

void TextPieces::resume(std::string_view head, std::size_t lines_before) {
    parse(head);  // no point line in it: a header there names the columns
    state_->at_file_start = false;
    state_->body_found = true;
    state_->lines_before = lines_before;
}

TextLineCounts count_text_lines(std::string_view piece) {
    TextLineCounts counts;
    for_each_data_line({piece}, [&](std::string_view, std::size_t) { ++counts.data_lines; });
    counts.lines = line_breaks(piece);
    return counts;
}

TextBody text_body_of(const FileHandle& file, std::uint64_t size) {
    std::string prefix;
    for (std::uint64_t want = kHeaderWindow;; want *= 2) {
        prefix.resize(static_cast<std::size_t>(std::min(want, size)));
        prefix.resize(file.read_at(0, prefix.data(), prefix.size()));
        const std::string_view data = skip_bom(prefix);
        const std::size_t bom = prefix.size() - data.size();
        if (const std::optional<Body> body = find_body_in(data, want >= size || prefix.size() < want))
            return {bom + body->begin, body->lines_before};
    }
}

void TextPieces::finish() const {
    const State& st = *state_;
    if (!st.any_points && st.any_bytes) fail_no_points(st.header ? st.header_line : st.first_line, st.header, name_);
}

}  // namespace detail

// Parses text point data line by line; the first content line may be a
// header. Large inputs are parsed in chunks in parallel.
std::vector<Point> parse_text_points(std::string_view data, const std::string& name) {
    data = skip_bom(data);
    const Body body = find_body(data);
    std::vector<Point> points = parse_body(data, body, name);
    if (points.empty() && !data.empty()) fail_no_points(first_written_line(data, 0, body.header), body.header, name);
    return points;
}

// Reads the whole file into memory, then parses it. read(2) rather than mmap:
// a mapped file that another process truncates raises SIGBUS on the lost pages,
// while read(2) just returns fewer bytes, which parse as a shorter file or fail
// cleanly on a broken last line.
std::vector<Point> read_text_points(const std::string& path) {
    const detail::FileData file(path);
    return parse_text_points(file.bytes(), path);
}

}  // namespace peel::io
