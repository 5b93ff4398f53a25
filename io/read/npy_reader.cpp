// Reader for NumPy .npy files: versions 1.0, 2.0 and 3.0, dtype f4 or f8 in
// either byte order, C order, shape (N, 2) or (N, 3) (a third column is ignored).
#include "peel/io/npy_reader.hpp"

#include <cctype>
#include <cstdint>
#include <optional>

#include "peel/io/error.hpp"
#include "read/binary.hpp"
#include "read/file_data.hpp"
#include "read/npy_layout.hpp"

namespace peel::io {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";

// What the header dictionary says.
struct Header {
    std::string descr;
    std::optional<bool> fortran_order;
    std::optional<std::vector<std::uint64_t>> shape;
};

// Throws a header error for the named file.
[[noreturn]] void fail(const std::string& name, const std::string& message) {
    throw IoError(name, 0, message);
}

// A cursor over the header's Python dict literal, e.g.
// {'descr': '<f8', 'fortran_order': False, 'shape': (10, 2), }
class DictParser {
public:
    DictParser(std::string_view text, const std::string& name) : s_(text), name_(name) {}

    // Parses the whole dictionary.
    Header parse() {
        Header h;
        expect('{');
        while (peek() != '}') {
            const std::string key = string_literal();
            expect(':');
            if (key == "descr") h.descr = descr();
            else if (key == "fortran_order") h.fortran_order = boolean();
            else if (key == "shape") h.shape = tuple();
            else fail(name_, "NPY header: unexpected key '" + key + "'");
            if (peek() == ',') ++i_;
        }
        return h;
    }

private:
    // Throws a parse error quoting the header.
    [[noreturn]] void error(const std::string& what) {
        fail(name_, "NPY header: " + what + " at offset " + std::to_string(i_) + " of \"" + std::string(s_) + "\"");
    }
    // The next character after blanks; throws at the end.
    char peek() {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
        if (i_ >= s_.size()) error("unexpected end");
        return s_[i_];
    }
    // Steps over c; throws when something else comes.
    void expect(char c) {
        if (peek() != c) error(std::string("expected '") + c + "'");
        ++i_;
    }
    // A quoted string, without its quotes.
    std::string string_literal() {
        const char quote = peek();
        if (quote != '\'' && quote != '"') error("expected a string");
        const std::size_t end = s_.find(quote, ++i_);
        if (end == std::string_view::npos) error("unterminated string");
        std::string text(s_.substr(i_, end - i_));
        i_ = end + 1;
        return text;
    }
    // The dtype string; structured dtypes (lists) are refused.
    std::string descr() {
        if (peek() == '[')
            fail(name_, "NPY structured dtypes are not supported; expected '<f4', '<f8', '>f4' or '>f8'");
        return string_literal();
    }
    // True or False.
    bool boolean() {
        peek();
        for (const auto& [word, value] : {std::pair{std::string_view("True"), true}, {"False", false}}) {
            if (s_.substr(i_, word.size()) == word) {
                i_ += word.size();
                return value;
            }
        }
        error("expected True or False");
    }
    // A tuple of dimensions: "(10, 2)", "(8,)", "()".
    std::vector<std::uint64_t> tuple() {
        std::vector<std::uint64_t> dims;
        expect('(');
        while (peek() != ')') {
            std::uint64_t v = 0;
            const auto [end, ec] = std::from_chars(s_.data() + i_, s_.data() + s_.size(), v);
            if (ec != std::errc()) error("expected a dimension");
            i_ = static_cast<std::size_t>(end - s_.data());
            dims.push_back(v);
            if (peek() == ',') ++i_;
        }
        ++i_;
        return dims;
    }

    std::string_view s_;
    const std::string& name_;
    std::size_t i_ = 0;
};

// Where the array data starts and what the header says.
struct Layout {
    std::size_t data_offset = 0;
    Header header;
};

// Reads the magic, the version and the header dictionary.
Layout read_layout(std::string_view data, const std::string& name) {
    if (data.substr(0, kMagic.size()) != kMagic) fail(name, "not a NPY file: missing the \\x93NUMPY signature");
    if (data.size() < 10) fail(name, "truncated NPY header");
    const auto major = static_cast<unsigned char>(data[6]);
    const auto minor = static_cast<unsigned char>(data[7]);
    if (major < 1 || major > 3 || minor != 0)
        fail(name, "NPY version " + std::to_string(major) + "." + std::to_string(minor) +
                       " is not supported (1.0, 2.0 and 3.0 are)");
    const std::size_t len_size = major == 1 ? 2 : 4;
    if (data.size() < 6 + 2 + len_size) fail(name, "truncated NPY header");
    const std::size_t header_len = major == 1 ? detail::load_le<std::uint16_t>(data.data() + 8)
                                              : detail::load_le<std::uint32_t>(data.data() + 8);
    const std::size_t begin = 8 + len_size;
    if (data.size() - begin < header_len) fail(name, "truncated NPY header");
    return {begin + header_len, DictParser(data.substr(begin, header_len), name).parse()};
}

// Checks the header describes an array peel can read; returns the value size.
std::size_t check_header(const Header& h, const std::string& name) {
    const bool known = h.descr.size() == 3 && (h.descr[0] == '<' || h.descr[0] == '>') && h.descr[1] == 'f' &&
                       (h.descr[2] == '4' || h.descr[2] == '8');
    if (!known)
        fail(name, "NPY dtype '" + h.descr + "' is not supported; expected '<f4', '<f8', '>f4' or '>f8'");
    if (!h.fortran_order || !h.shape) fail(name, "NPY header: missing 'fortran_order' or 'shape'");
    if (*h.fortran_order)
        fail(name, "NPY arrays in Fortran order are not supported; save a C-order array "
                   "(numpy.ascontiguousarray) so that fortran_order is False");
    const auto& shape = *h.shape;
    if (shape.size() != 2 || (shape[1] != 2 && shape[1] != 3)) {
        std::string text = "(";
        for (std::size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
        fail(name, "NPY shape " + text + (shape.size() == 1 ? ",)" : ")") +
                       " is not supported; expected (N, 2) or (N, 3)");
    }
    return h.descr[2] == '4' ? 4 : 8;
}

// Fills the points from rows of cols values of type T in the given byte order.
template <class T>
std::vector<Point> rows_to_points(const char* base, std::size_t rows, std::size_t cols, bool big,
                                  const std::string& name, std::uint64_t first_row) {
    std::vector<Point> points = detail::point_buffer(rows);
    const std::size_t stride = cols * sizeof(T);
    detail::fill_points(
        points,
        [&](std::size_t i) {
            const char* row = base + i * stride;
            return Point{static_cast<double>(detail::load<T>(row, big)),
                         static_cast<double>(detail::load<T>(row + sizeof(T), big))};
        },
        name, "record", first_row);
    return points;
}

}  // namespace

namespace detail {

NpyLayout npy_layout(std::string_view head, const std::string& name) {
    const Layout layout = read_layout(head, name);
    NpyLayout out;
    out.value_size = check_header(layout.header, name);
    out.data_offset = layout.data_offset;
    out.rows = (*layout.header.shape)[0];
    out.cols = (*layout.header.shape)[1];
    out.big = layout.header.descr[0] == '>';
    out.descr = layout.header.descr;
    return out;
}

std::vector<Point> npy_rows(const char* base, std::size_t count, const NpyLayout& layout, const std::string& name,
                            std::uint64_t first_row) {
    if (layout.value_size == 4) return rows_to_points<float>(base, count, layout.cols, layout.big, name, first_row);
    return rows_to_points<double>(base, count, layout.cols, layout.big, name, first_row);
}

std::string npy_truncated(const NpyLayout& layout, std::uint64_t rows_held) {
    return "truncated: the header says " + std::to_string(layout.rows) + " rows of " + std::to_string(layout.cols) +
           " '" + layout.descr + "' values, the file holds " + std::to_string(rows_held);
}

}  // namespace detail

// Header first, then a size check, then the rows in parallel.
std::vector<Point> parse_npy_points(std::string_view data, const std::string& name) {
    const detail::NpyLayout layout = detail::npy_layout(data, name);
    const std::size_t available = data.size() - std::min(data.size(), layout.data_offset);
    if (layout.rows > available / layout.row_bytes()) fail(name, detail::npy_truncated(layout, available / layout.row_bytes()));
    return detail::npy_rows(data.data() + layout.data_offset, layout.rows, layout, name, 0);
}

// Reads the file and parses it.
std::vector<Point> read_npy_points(const std::string& path) {
    const detail::FileData file(path);
    return parse_npy_points(file.bytes(), path);
}

}  // namespace peel::io
