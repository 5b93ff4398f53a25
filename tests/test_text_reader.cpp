// Tests for the text point reader: separators, headers, comments, line
// endings, number forms, and the exact error messages.
#include <catch2/catch.hpp>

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

namespace fs = std::filesystem;
using peel::Point;
using peel::io::IoError;
using peel::io::parse_text_points;
using peel::io::read_text_points;

namespace {

// Parses text under the name used in the expected messages.
std::vector<Point> parse(const std::string& text) { return parse_text_points(text, "pts.xy"); }

// Writes bytes to a file in the test temp folder and returns its path.
std::string write_temp(const std::string& name, const std::string& bytes) {
    const fs::path path = fs::path(PEEL_TEST_TMP) / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
}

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

// Reads a whole file into a string.
std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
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
    CHECK(parse("# made by hand\n\nX Y\n1 2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("x y\n").empty());
    CHECK(parse("1 label\n").empty());  // second field is text: a header
}

TEST_CASE("a header naming x and y picks those columns", "[text_reader]") {
    CHECK(parse("id,x,y,z\n7,1,2,3\n8,4,5,6\n") == std::vector<Point>{{1, 2}, {4, 5}});
    CHECK(parse("\"X\";\"Y\"\n1;2\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("\"id\" ; \"Y\" ; \"X\"\nabc;2;1\n") == std::vector<Point>{{1, 2}});
    CHECK(parse("y x\n1 2\n") == std::vector<Point>{{2, 1}});
    CHECK(parse("a x b\n1 2 3\n") == std::vector<Point>{{1, 2}});  // no y: columns 0 and 1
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

TEST_CASE("input without data lines gives no points", "[text_reader]") {
    CHECK(parse("").empty());
    CHECK(parse("\n\r\n\r").empty());
    CHECK(parse("# only\n# comments\n").empty());
    CHECK(parse("\xEF\xBB\xBF").empty());
    CHECK(read_text_points(write_temp("empty.xy", "")).empty());
}

TEST_CASE("reading files", "[text_reader]") {
    const std::string path = write_temp("two.xy", "x,y\r\n1,2\r\n3,4\r\n");
    CHECK(read_text_points(path) == std::vector<Point>{{1, 2}, {3, 4}});
    const std::string bad = write_temp("bad.xy", "1 2\n3\n");
    REQUIRE_THROWS_WITH(read_text_points(bad), bad + ":2: expected 2 coordinates, got 1");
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
        CHECK(points.size() == count_nonblank_lines(slurp(entry.path())));
        CHECK(!points.empty());
        ++files;
    }
    CHECK(files > 0);
}
