// Tests for the text point reader: separators, headers, comments, line
// endings, number forms, and the exact error messages.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "peel/io/error.hpp"
#include "peel/io/text_reader.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using peel::Point;
using peel::io::IoError;
using peel::io::parse_text_points;
using peel::io::read_text_points;
using peel::testing::read_file;
using peel::testing::write_temp;

namespace {

// Parses text under the name used in the expected messages.
std::vector<Point> parse(const std::string& text) { return parse_text_points(text, "pts.xy"); }

// Counts lines holding something besides blanks, for any line ending.
std::size_t count_nonblank_lines(const std::string& text) {
    std::size_t count = 0;
    bool content = false;
    for (const char c : text) {
        if (c == '\n' || c == '\r') {
            count += content;
            content = false;
        } else if (c != ' ' && c != '\t') {
            content = true;
        }
    }
    return count + content;
}

}  // namespace

TEST_CASE("fields may be separated by blanks, commas or semicolons", "[text_reader]") {
    const std::vector<Point> expected{{1, 2}, {3.5, -4}};
    CHECK(parse("1 2\n3.5 -4\n") == expected);
    CHECK(parse("1\t2\n3.5\t-4\n") == expected);
    CHECK(parse("1,2\n3.5,-4\n") == expected);
    CHECK(parse("1;2\n3.5;-4\n") == expected);
    CHECK(parse("  1 \t  2  \n\t3.5    -4\t\n") == expected);
    CHECK(parse("1 , 2\n 3.5 ;\t-4 \n") == expected);
}

TEST_CASE("columns after x and y are ignored whatever they hold", "[text_reader]") {
    CHECK(parse("1 2 3\n4 5 foo bar\n6,7,,x\n8;9;\"q\";\n") ==
          std::vector<Point>{{1, 2}, {4, 5}, {6, 7}, {8, 9}});
}

TEST_CASE("the first content line may be a header", "[text_reader]") {
    CHECK(parse("x y\n1 2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("lon,lat\n1,2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("Longitude;Latitude\n1;2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("easting northing\n1 2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("# made by hand\n\nX Y\n1 2\n") == std::vector<Point>{{1, 2}});
}

// Regression: "hello world" and any one-line non-numeric file read as a header and gave 0 points, exit 0.
TEST_CASE("a header must name x and y columns, else the line is a bad point line", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("hello world\n"), "pts.xy:1: expected a number, got \"hello\"");
    REQUIRE_THROWS_WITH(parse("1 label\n"), "pts.xy:1: expected a number, got \"label\"");
    REQUIRE_THROWS_WITH(parse("a b c\n1 2 3\n"), "pts.xy:1: expected a number, got \"a\"");
    REQUIRE_THROWS_WITH(parse("x z\n1 2\n"), "pts.xy:1: expected a number, got \"x\"");  // no y: not a header
    REQUIRE_THROWS_WITH(parse("\n# note\nlat only\n1 2\n"), "pts.xy:3: expected a number, got \"lat\"");
}

TEST_CASE("a text that is not empty but holds no point line is an error naming its first line", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("x y\n"), "pts.xy:1: no points: the header \"x y\" has no point line after it");
    REQUIRE_THROWS_WITH(parse("\n\n x,y \n# c\n"), "pts.xy:3: no points: the header \" x,y \" has no point line after it");
    REQUIRE_THROWS_WITH(parse("# only\n# comments\n"),
                        "pts.xy:1: no points: the file holds only comments and blank lines, the first \"# only\"");
    REQUIRE_THROWS_WITH(parse("\n\r\n\r"), "pts.xy:1: no points: the file holds only blank lines");
}

TEST_CASE("a header naming x and y picks those columns", "[text_reader]") {
    CHECK(parse("id,x,y,z\n7,1,2,3\n8,4,5,6\n") == std::vector<Point>{{1, 2}, {4, 5}});
    CHECK(parse("\"X\";\"Y\"\n1;2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("\"id\" ; \"Y\" ; \"X\"\nabc;2;1\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("y x\n1 2\n") == std::vector<Point>{{2, 1}});
    CHECK(parse("id lat lon\n7 2 1\n") == std::vector<Point>{{1, 2}});
}

TEST_CASE("only the first content line can be a header", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("1 2\nx y\n"), "pts.xy:2: expected a number, got \"x\"");
    REQUIRE_THROWS_WITH(parse("x y\n1 2\nx y\n"), "pts.xy:3: expected a number, got \"x\"");
}

TEST_CASE("comments and blank lines are skipped", "[text_reader]") {
    CHECK(parse("# whole line\n1 2 # trailing\n#\n3 4#tight\n   # indented\n") ==
          std::vector<Point>{{1, 2}, {3, 4}});
    CHECK(parse("\n\n  \t\n1 2\n\n \n3 4\n\n") == std::vector<Point>{{1, 2}, {3, 4}});
    REQUIRE_THROWS_WITH(parse("\n# c\n1 2\n\nfoo 1\n"), "pts.xy:5: expected a number, got \"foo\"");
}

TEST_CASE("LF, CRLF and CR line endings, with editor line numbers", "[text_reader]") {
    const std::vector<Point> expected{{1, 2}, {3, 4}};
    CHECK(parse("1 2\n3 4\n") == expected);
    CHECK(parse("1 2\r\n3 4\r\n") == expected);
    CHECK(parse("1 2\r3 4\r") == expected);
    REQUIRE_THROWS_WITH(parse("1 2\n3 4\nfoo 5\n"), "pts.xy:3: expected a number, got \"foo\"");
    REQUIRE_THROWS_WITH(parse("1 2\r\n3 4\r\nfoo 5\r\n"), "pts.xy:3: expected a number, got \"foo\"");
    REQUIRE_THROWS_WITH(parse("1 2\r3 4\rfoo 5\r"), "pts.xy:3: expected a number, got \"foo\"");
    REQUIRE_THROWS_WITH(parse("1 2\r\r\nfoo 5"), "pts.xy:3: expected a number, got \"foo\"");
    REQUIRE_THROWS_WITH(parse("1 2\r\n3 4\r5 6\n\r\nfoo"), "pts.xy:5: expected a number, got \"foo\"");
}

TEST_CASE("a UTF-8 byte order mark is skipped", "[text_reader]") {
    CHECK(parse("\xEF\xBB\xBF" "1 2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("\xEF\xBB\xBF" "x,y\n1,2\n") == std::vector<Point>{{1, 2}});
    REQUIRE_THROWS_WITH(parse("1 2\n\xEF\xBB\xBF" "3 4\n"),
                        "pts.xy:2: expected a number, got \"\xEF\xBB\xBF" "3\"");
}

TEST_CASE("number forms accepted", "[text_reader]") {
    const auto points = parse("1 -2.5\n+3 1e-300\n.5 5.\n-0 1E+5\n+.25 -7e2\n");
    REQUIRE(points.size() == 5);
    CHECK(points[0] == Point{1, -2.5});
    CHECK(points[1] == Point{3, 1e-300});
    CHECK(points[2] == Point{0.5, 5.0});
    CHECK(points[3] == Point{0.0, 1e5});
    CHECK(std::signbit(points[3].x));
    CHECK(points[4] == Point{0.25, -700});
}

TEST_CASE("a field must be entirely a number", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("1 2\n12abc 1\n"), "pts.xy:2: expected a number, got \"12abc\"");
    REQUIRE_THROWS_WITH(parse("1 2\n1 2x\n"), "pts.xy:2: expected a number, got \"2x\"");
    REQUIRE_THROWS_WITH(parse("1 2\n+-3 1\n"), "pts.xy:2: expected a number, got \"+-3\"");
    REQUIRE_THROWS_WITH(parse("1 2\n++3 1\n"), "pts.xy:2: expected a number, got \"++3\"");
    REQUIRE_THROWS_WITH(parse("1 2\n+ 1\n"), "pts.xy:2: expected a number, got \"+\"");
    REQUIRE_THROWS_WITH(parse("1 2\n1.2.3 1\n"), "pts.xy:2: expected a number, got \"1.2.3\"");
    REQUIRE_THROWS_WITH(parse("1 2\n0x10 1\n"), "pts.xy:2: expected a number, got \"0x10\"");
}

TEST_CASE("error: a field that is not a number", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("1 2\n3 4\nfoo 5\n"), "pts.xy:3: expected a number, got \"foo\"");
    const std::string long_field(50, 'a');
    REQUIRE_THROWS_WITH(parse("1 2\n" + long_field + " 1\n"),
                        "pts.xy:2: expected a number, got \"" + std::string(40, 'a') + "...\"");
    const std::string field_40(40, 'b');
    REQUIRE_THROWS_WITH(parse("1 2\n" + field_40 + " 1\n"),
                        "pts.xy:2: expected a number, got \"" + field_40 + "\"");
}

TEST_CASE("error: too few coordinates", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("1 2\n3 4\n5 6\n7\n"), "pts.xy:4: expected 2 coordinates, got 1");
    REQUIRE_THROWS_WITH(parse("7\n"), "pts.xy:1: expected 2 coordinates, got 1");
    REQUIRE_THROWS_WITH(parse("1 2\n7 # 8\n"), "pts.xy:2: expected 2 coordinates, got 1");
    REQUIRE_THROWS_WITH(parse("id,x,y\n1,2,3\n1,2\n"), "pts.xy:3: expected 2 coordinates, got 1");
    REQUIRE_THROWS_WITH(parse("id,x,y\n1\n"), "pts.xy:2: expected 2 coordinates, got 0");
}

TEST_CASE("error: coordinates that are not finite", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("1 2\n3 4\n5 6\n7 8\nnan 1\n"), "pts.xy:5: coordinate is not finite: \"nan\"");
    REQUIRE_THROWS_WITH(parse("1 NaN\n"), "pts.xy:1: coordinate is not finite: \"NaN\"");
    REQUIRE_THROWS_WITH(parse("inf 1\n"), "pts.xy:1: coordinate is not finite: \"inf\"");
    REQUIRE_THROWS_WITH(parse("1 -Infinity\n"), "pts.xy:1: coordinate is not finite: \"-Infinity\"");
    REQUIRE_THROWS_WITH(parse("1 +inf\n"), "pts.xy:1: coordinate is not finite: \"+inf\"");
    REQUIRE_THROWS_WITH(parse("1e400 1\n"), "pts.xy:1: coordinate is not finite: \"1e400\"");
    REQUIRE_THROWS_WITH(parse("1 -1e400\n"), "pts.xy:1: coordinate is not finite: \"-1e400\"");
    CHECK(parse("1e-400 1\n") == std::vector<Point>{{0, 1}});  // underflow is fine
}

TEST_CASE("error: an empty x or y field between delimiters", "[text_reader]") {
    REQUIRE_THROWS_WITH(parse("1,,2\n"), "pts.xy:1: expected a number, got \"\"");
    REQUIRE_THROWS_WITH(parse("1,2\n,1,2\n"), "pts.xy:2: expected a number, got \"\"");
    REQUIRE_THROWS_WITH(parse("1 ; \n"), "pts.xy:1: expected a number, got \"\"");
    REQUIRE_THROWS_WITH(parse("1 2\n ; \n"), "pts.xy:2: expected a number, got \"\"");
}

TEST_CASE("errors carry the file and line", "[text_reader]") {
    try {
        parse("1 2\r\nbad 3\r\n");
        FAIL("no error");
    } catch (const IoError& e) {
        CHECK(e.file() == "pts.xy");
        CHECK(e.line() == 2);
        CHECK(std::string(e.what()) == "pts.xy:2: expected a number, got \"bad\"");
    }
}

TEST_CASE("the last line needs no line break", "[text_reader]") {
    CHECK(parse("1 2\n3 4") == std::vector<Point>{{1, 2}, {3, 4}});
    CHECK(parse("1 2\r3 4") == std::vector<Point>{{1, 2}, {3, 4}});
    CHECK(parse("1 2") == std::vector<Point>{{1, 2}});
    CHECK(parse("1 2 # end") == std::vector<Point>{{1, 2}});
}

TEST_CASE("an empty input gives no points", "[text_reader]") {
    CHECK(parse("").empty());
    CHECK(parse("\xEF\xBB\xBF").empty());
    CHECK(read_text_points(write_temp("empty.xy", "")).empty());
}

TEST_CASE("reading files", "[text_reader]") {
    const std::string path = write_temp("two.xy", "x,y\r\n1,2\r\n3,4\r\n");
    CHECK(read_text_points(path) == std::vector<Point>{{1, 2}, {3, 4}});
    const std::string bad = write_temp("bad.xy", "1 2\n3\n");
    REQUIRE_THROWS_WITH(read_text_points(bad), bad + ":2: expected 2 coordinates, got 1");
}

TEST_CASE("a file read in parallel pieces comes back whole, its last line and a line across pieces too", "[text_reader]") {
    std::string text;
    std::vector<Point> expected;
    for (int k = 0; text.size() < (std::size_t{20} << 20) + 333; ++k) {  // past two 8 MiB pieces, ending mid-piece
        expected.push_back({k * 0.5, -k * 0.25});
        text += std::to_string(k * 0.5) + " " + std::to_string(-k * 0.25) + "\n";
    }
    text += "7 8";  // no final line break
    expected.push_back({7, 8});
    const std::string path = write_temp("pieces.xy", text);
    CHECK(read_text_points(path) == expected);
    const std::string bad = write_temp("pieces_bad.xy", text + "\n9\n");
    REQUIRE_THROWS_WITH(read_text_points(bad), bad + ":" + std::to_string(expected.size() + 1) + ": expected 2 coordinates, got 1");
    fs::remove(path);
    fs::remove(bad);
}

TEST_CASE("a missing file or a directory cannot be opened", "[text_reader]") {
    const std::string missing = (fs::path(PEEL_TEST_TMP) / "no-such-file.xy").string();
    REQUIRE_THROWS_WITH(read_text_points(missing), missing + ": cannot open: No such file or directory");
    try {
        read_text_points(missing);
        FAIL("no error");
    } catch (const IoError& e) {
        CHECK(e.file() == missing);
        CHECK(e.line() == 0);
    }
    const std::string dir = PEEL_TEST_TMP;
    REQUIRE_THROWS_WITH(read_text_points(dir), dir + ": cannot open: Is a directory");
}

TEST_CASE("doubles written with %.17g read back exactly", "[text_reader]") {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> uniform(-1e6, 1e6);
    std::uniform_int_distribution<int> exponent(-300, 300);
    std::vector<Point> points;
    for (int i = 0; i < 2000; ++i) {
        const double scale = std::ldexp(1.0, exponent(rng));
        points.push_back({uniform(rng) * scale, uniform(rng)});
    }
    points.push_back({std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()});
    points.push_back({std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min()});
    points.push_back({0.1, 1.0 / 3.0});
    std::string text;
    char buffer[64];
    for (const Point& p : points) {
        std::snprintf(buffer, sizeof buffer, "%.17g %.17g\n", p.x, p.y);
        text += buffer;
    }
    CHECK(read_text_points(write_temp("roundtrip.xy", text)) == points);
}

TEST_CASE("the authors' input files parse, one point per non-blank line", "[text_reader]") {
    const fs::path dir = fs::path(PEEL_SHARED_DIR) / "benchmark-data/peeling_the_longest/Reconstruct/Input_Files";
    if (!fs::is_directory(dir)) {
        WARN("skipped: no folder " << dir.string());
        return;
    }
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".txt") continue;
        INFO(entry.path().string());
        const auto points = read_text_points(entry.path().string());
        CHECK(points.size() == count_nonblank_lines(read_file(entry.path().string())));
        CHECK(!points.empty());
        ++files;
    }
    CHECK(files > 0);
}

// ---- large inputs, parsed in chunks in parallel -------------------------------------
// The reader parses an input of 1 MiB or more (after any BOM) in chunks that
// end at the first line start at or after each multiple of 1 MiB; the tests
// below put line breaks and bad lines right at those places.

namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;

// A generated point file: its text, where each line starts and how long its
// content is, and the points the reader should give.
struct Generated {
    std::string text;
    std::vector<std::size_t> starts;
    std::vector<std::size_t> lengths;
    std::vector<Point> points;
};

// Appends one line (content, then ending) to a generated file.
void add_line(Generated& g, const std::string& content, const std::string& eol) {
    g.starts.push_back(g.text.size());
    g.lengths.push_back(content.size());
    g.text += content;
    g.text += eol;
}

// The text of generated point i; separators and trailing comments vary.
std::string point_content(std::size_t i) {
    const char* separator = i % 3 == 0 ? " " : i % 3 == 1 ? "," : " ;\t";
    std::string content = std::to_string(i) + ".5" + separator + std::to_string(i * 7919 % 100003) + ".75";
    if (i % 7 == 0) content += " # c";
    return content;
}

// Generated point i: exact in binary, and different on each line.
Point point_value(std::size_t i) { return {double(i) + 0.5, double(i * 7919 % 100003) + 0.75}; }

// Appends a line holding the next point, with pad trailing blanks.
void add_point(Generated& g, const std::string& eol, std::size_t pad = 0) {
    add_line(g, point_content(g.points.size()) + std::string(pad, ' '), eol);
    g.points.push_back(point_value(g.points.size()));
}

// Appends the next line of the pattern: mostly points, now and then a
// comment or a blank (never empty) line; the line ending cycles through eols.
void add_next(Generated& g, const std::vector<std::string>& eols) {
    const std::string& eol = eols[g.starts.size() % eols.size()];
    const std::size_t n = g.starts.size() % 41;
    if (n == 17) add_line(g, "# a comment line", eol);
    else if (n == 29) add_line(g, " \t ", eol);
    else add_point(g, eol);
}

// Appends lines until the text is at least size bytes long.
void add_until(Generated& g, std::size_t size, const std::vector<std::string>& eols) {
    while (g.text.size() < size) add_next(g, eols);
}

// Appends lines so that the next line break starts exactly at offset.
void add_break_at(Generated& g, std::size_t offset, const std::vector<std::string>& eols) {
    while (g.text.size() + 64 < offset) add_next(g, eols);
    const std::size_t length = point_content(g.points.size()).size();
    add_point(g, eols[g.starts.size() % eols.size()], offset - g.text.size() - length);
}

// A file of about size bytes with the given line endings.
Generated generate(std::size_t size, const std::vector<std::string>& eols) {
    Generated g;
    add_until(g, size, eols);
    return g;
}

// 1-based number of the first line that starts at or after offset.
std::size_t first_line_from(const Generated& g, std::size_t offset) {
    return std::size_t(std::lower_bound(g.starts.begin(), g.starts.end(), offset) - g.starts.begin()) + 1;
}

// Overwrites a line's content with letters and returns the error it makes.
std::string spoil(std::string& text, const Generated& g, std::size_t line) {
    const std::string field(g.lengths.at(line - 1), 'z');
    text.replace(g.starts.at(line - 1), field.size(), field);
    const std::string shown = field.size() > 40 ? field.substr(0, 40) + "..." : field;
    return "pts.xy:" + std::to_string(line) + ": expected a number, got \"" + shown + "\"";
}

// The error message parsing text gives, or "" when it parses.
std::string parse_error(const std::string& text) {
    try {
        parse(text);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("large LF, CRLF, CR-only and mixed inputs parse as line by line", "[text_reader][chunked]") {
    const std::vector<std::vector<std::string>> endings{{"\n"}, {"\r\n"}, {"\r"}, {"\n", "\r\n", "\r", "\r\n"}};
    for (const auto& eols : endings) {
        INFO("first line ending " << int(eols[0].back()) << ", " << eols.size() << " kinds");
        const Generated g = generate(5 * kMiB + 12345, eols);
        REQUIRE(g.points.size() > 200000);
        CHECK(parse(g.text) == g.points);
        CHECK(parse(g.text.substr(0, g.starts.back() + g.lengths.back())) == g.points);  // no last break
    }
}

TEST_CASE("a large file read from disk parses as line by line", "[text_reader][chunked]") {
    const Generated g = generate(3 * kMiB, {"\r\n"});
    CHECK(read_text_points(write_temp("large.xy", g.text)) == g.points);
}

TEST_CASE("a large input keeps its header, BOM and leading comments", "[text_reader][chunked]") {
    Generated g;
    g.text = "\xEF\xBB\xBF";
    add_line(g, "# made by a test", "\r\n");
    add_line(g, "", "\r\n");
    add_line(g, "\"Y\" \"X\"", "\r\n");
    add_until(g, 4 * kMiB, {"\r\n"});
    std::vector<Point> swapped;
    for (const Point& p : g.points) swapped.push_back({p.y, p.x});
    CHECK(parse(g.text) == swapped);
    std::string text = g.text;
    const std::size_t line = first_line_from(g, 2 * kMiB + 3);  // chunks are cut after the BOM
    const std::string expected = spoil(text, g, line);
    CHECK(parse_error(text) == expected);
}

TEST_CASE("a bad line next to a chunk boundary reports its own line", "[text_reader][chunked]") {
    for (const auto& eols : std::vector<std::vector<std::string>>{{"\n"}, {"\r\n"}, {"\r"}, {"\r", "\n", "\r\n"}}) {
        const Generated g = generate(5 * kMiB, eols);
        for (std::size_t k = 1; k <= 4; ++k) {
            const std::size_t first = first_line_from(g, k * kMiB);
            for (const std::size_t line : {first - 2, first - 1, first, first + 1}) {
                INFO("boundary " << k << ", line " << line << ", " << eols.size() << " endings");
                std::string text = g.text;
                const std::string expected = spoil(text, g, line);
                CHECK(parse_error(text) == expected);
            }
        }
    }
}

TEST_CASE("a bad line in the last chunk reports its own line", "[text_reader][chunked]") {
    const Generated g = generate(3 * kMiB + 500, {"\r\n"});
    std::string text = g.text;
    const std::string expected = spoil(text, g, g.starts.size());
    CHECK(parse_error(text) == expected);
    const std::string missing = g.text + "7";  // a last line without a line break
    CHECK(parse_error(missing) ==
          "pts.xy:" + std::to_string(g.starts.size() + 1) + ": expected 2 coordinates, got 1");
}

TEST_CASE("with bad lines in several chunks the first one is reported", "[text_reader][chunked]") {
    const Generated g = generate(6 * kMiB, {"\n"});
    const std::size_t early = first_line_from(g, kMiB + 1000);
    const std::size_t late = first_line_from(g, 4 * kMiB + 1000);
    std::string text = g.text;
    spoil(text, g, late);
    const std::string expected = spoil(text, g, early);
    spoil(text, g, first_line_from(g, 5 * kMiB));
    spoil(text, g, early + 3);
    CHECK(parse_error(text) == expected);
    std::string adjacent = g.text;  // the later chunk may well fail first
    const std::string adjacent_expected = spoil(adjacent, g, first_line_from(g, 3 * kMiB) - 1);
    spoil(adjacent, g, first_line_from(g, 3 * kMiB));
    CHECK(parse_error(adjacent) == adjacent_expected);
    std::string first_and_last = g.text;
    const std::string first_expected = spoil(first_and_last, g, 5);
    spoil(first_and_last, g, g.starts.size());
    CHECK(parse_error(first_and_last) == first_expected);
}

TEST_CASE("a CRLF across a chunk boundary makes no extra line", "[text_reader][chunked]") {
    Generated g;
    add_break_at(g, kMiB - 1, {"\r\n"});
    add_break_at(g, 2 * kMiB - 1, {"\r\n"});
    add_break_at(g, 3 * kMiB, {"\r\n"});  // and one just after a boundary
    add_until(g, 4 * kMiB, {"\r\n"});
    REQUIRE(g.text.substr(kMiB - 1, 2) == "\r\n");
    REQUIRE(g.text.substr(2 * kMiB - 1, 2) == "\r\n");
    REQUIRE(g.text.substr(3 * kMiB, 2) == "\r\n");
    CHECK(parse(g.text) == g.points);
    for (const std::size_t offset : {kMiB + 1, 2 * kMiB + 1, 3 * kMiB + 2}) {
        const std::size_t first = first_line_from(g, offset);
        REQUIRE(g.starts[first - 1] == offset);
        for (const std::size_t line : {first - 1, first, first + 5}) {
            INFO("line " << line);
            std::string text = g.text;
            const std::string expected = spoil(text, g, line);
            CHECK(parse_error(text) == expected);
        }
    }
    std::string late = g.text;
    const std::string expected = spoil(late, g, g.starts.size() - 1);
    CHECK(parse_error(late) == expected);
}

TEST_CASE("a lone CR at a chunk boundary ends its line", "[text_reader][chunked]") {
    Generated g;
    add_break_at(g, kMiB - 1, {"\r"});
    add_break_at(g, 2 * kMiB - 1, {"\n", "\r"});
    add_until(g, 3 * kMiB, {"\r"});
    REQUIRE(g.text[kMiB - 1] == '\r');
    CHECK(parse(g.text) == g.points);
    std::string text = g.text;
    const std::string expected = spoil(text, g, first_line_from(g, kMiB));
    CHECK(parse_error(text) == expected);
}

// Plain "x y" lines skip the field splitter; these look plain up to a point
// and must read (or fail) exactly as the splitter reads them.
TEST_CASE("plain-line fast path: look-alikes read as the field splitter reads them", "[text_reader]") {
    CHECK(parse("1 ,2\n3; 4\n5\t6\n  7   8   junk\n+9 10\n1e-400 11\n") ==
          std::vector<Point>{{1, 2}, {3, 4}, {5, 6}, {7, 8}, {9, 10}, {0, 11}});
    REQUIRE_THROWS_WITH(parse("1, ,2\n"), "pts.xy:1: expected a number, got \"\"");
    REQUIRE_THROWS_WITH(parse("1,\n"), "pts.xy:1: expected a number, got \"\"");
    REQUIRE_THROWS_WITH(parse("0 0\n1 2x\n"), "pts.xy:2: expected a number, got \"2x\"");  // first: a header
    REQUIRE_THROWS_WITH(parse("0 0\n1x 2\n"), "pts.xy:2: expected a number, got \"1x\"");
    REQUIRE_THROWS_WITH(parse("1 2,\n3 .\n"), "pts.xy:2: expected a number, got \".\"");
    REQUIRE_THROWS_WITH(parse("1 inf\n"), "pts.xy:1: coordinate is not finite: \"inf\"");
}
