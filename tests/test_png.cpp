// The pictures at any size: .png (decoded by libpng's own reader, not our
// writer), its layout, scale bar and determinism across paths; --size and
// --svg-points on the command line; the .svg's point modes and scale bar.
#include <png.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <catch2/catch.hpp>

#include "peel/io/error.hpp"
#include "peel/io/writers.hpp"
#include "io/write/raster.hpp"
#include "extreme_squares.hpp"
#include "sample_result.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace peel;
using io::Format;
using peel::testing::isolated_temp_path;
using peel::testing::read_file;
using peel::testing::run_peel;
using peel::testing::shell_quoted;
using peel::testing::temp_path;

namespace {

using Rgb = std::tuple<int, int, int>;
constexpr Rgb kWhite{255, 255, 255}, kOuter{0x1c, 0x3f, 0x94}, kHole{0xf0, 0x7f, 0x0a}, kOpen{0x1f, 0x9a, 0x3e},
    kIsolated{0xd7, 0x19, 0x1c}, kText{0x33, 0x33, 0x33};

// A PNG decoded to RGB by libpng's simplified reader.
struct Image {
    unsigned width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    Rgb at(unsigned x, unsigned y) const {
        const std::size_t i = (std::size_t{y} * width + x) * 3;
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
    // Pixels of each colour.
    std::map<Rgb, std::size_t> histogram() const {
        std::map<Rgb, std::size_t> h;
        for (unsigned y = 0; y < height; ++y)
            for (unsigned x = 0; x < width; ++x) ++h[at(x, y)];
        return h;
    }
    std::size_t count(const Rgb& c) const {
        const auto h = histogram();
        return h.count(c) ? h.at(c) : 0;
    }
    // Pixels that are neither white nor a mark colour: the density shade.
    std::size_t greys() const {
        std::size_t n = 0;
        for (const auto& [c, k] : histogram()) {
            const auto [r, g, b] = c;
            if (c != kWhite && c != kText && r == g && g == b) n += k;
        }
        return n;
    }
};

Image decode(const std::string& bytes) {
    REQUIRE(bytes.size() > 8);
    REQUIRE(bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()) != 0);
    image.format = PNG_FORMAT_RGB;
    Image out;
    out.width = image.width;
    out.height = image.height;
    out.rgb.resize(PNG_IMAGE_SIZE(image));
    REQUIRE(png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr) != 0);
    return out;
}

using peel::testing::add_curve;
using peel::testing::Sample;

// The .png bytes write_result writes.
std::string png_of(std::span<const Point> points, const Reconstruction& r, const io::WriteOptions& options,
                   const std::string& name) {
    const std::string path = isolated_temp_path(name);
    io::write_result(path + ".png", Format::png, points, r, options);
    return read_file(path + ".png");
}

io::WriteOptions sized(unsigned w, unsigned h) {
    io::WriteOptions o;
    o.width = w;
    o.height = h;
    return o;
}

// A generated scene's .xy path.
std::string scene(const std::string& name, const std::string& kind, std::size_t points, double outliers = 0.0) {
    const std::string prefix = temp_path(name);
    const auto r = run_peel("generate " + kind + " --points " + std::to_string(points) + " --seed 3 --outliers " +
                            std::to_string(outliers) + " -q -o " + shell_quoted(prefix));
    REQUIRE(r.exit_code == 0);
    return prefix + ".xy";
}

// The bytes `peel reconstruct input -o out options` writes.
std::string reconstruct(const std::string& input, const std::string& out, const std::string& options = "") {
    fs::remove(out);
    const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " -q " + options);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    return read_file(out);
}

std::size_t occurrences(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
    return n;
}

}  // namespace

// ---------------------------------------------------------------- pieces

TEST_CASE("the scale bar is a round length about a fifth of the width, labelled", "[png][scale]") {
    using io::detail::scale_bar;
    const auto bar = scale_bar(1.0, 190.0);
    CHECK(bar.length == 200.0);
    CHECK(bar.pixels == 200.0);
    CHECK(bar.label == "200");
    CHECK(scale_bar(1.0, 140.0).label == "100");
    CHECK(scale_bar(1.0, 350.0).label == "500");
    CHECK(scale_bar(1.0, 800.0).label == "1000");
    CHECK(scale_bar(0.001, 190.0).label == "0.2");
    CHECK(scale_bar(1e-5, 190.0).label == "0.002");
    CHECK(scale_bar(1e-9, 190.0).label == "2e-7");
    CHECK(scale_bar(1e4, 190.0).label == "2e6");
    CHECK(scale_bar(1e300, 190.0).label == "2e302");
    for (double upp : {1e-300, 3.7e-8, 0.42, 17.0, 6e9}) {
        const auto b = scale_bar(upp, 190.0);
        CHECK(b.pixels > 190.0 / 2.5);
        CHECK(b.pixels < 190.0 * 2.5);
    }
    CHECK(scale_bar(0.0, 190.0).pixels == 0.0);
    CHECK(scale_bar(std::numeric_limits<double>::infinity(), 190.0).pixels == 0.0);
    CHECK(scale_bar(std::nan(""), 190.0).pixels == 0.0);
}

TEST_CASE("the values of --size are read strictly", "[png][size]") {
    CHECK(io::parse_picture_size("800x600") == std::pair<unsigned, unsigned>{800, 600});
    CHECK(io::parse_picture_size("1920X1080") == std::pair<unsigned, unsigned>{1920, 1080});
    CHECK(io::parse_picture_size("1024") == std::pair<unsigned, unsigned>{1024, 0});
    CHECK(io::parse_picture_size("16x32768") == std::pair<unsigned, unsigned>{16, 32768});
    for (const char* bad : {"", "x", "0x5", "5x0", "0", "-800x600", "800x-600", "+800x600", "800x", "x600",
                            "800x600x2", "abc", "800 x 600", " 800", "800.5", "15x100", "32769", "99999999999999999999",
                            "32768x32768", "20000x20000"})
        CHECK_THROWS_WITH(io::parse_picture_size(bad), Catch::StartsWith("--size: ") && Catch::Contains(bad));
    try {
        io::parse_picture_size("15x100");
        FAIL("15x100 was accepted");
    } catch (const InvalidOption& e) {
        CHECK(e.name() == "--size");
        CHECK(e.value() == "15x100");
        CHECK(e.why() == "each side must be 16 to 32768 pixels");
    }
}

// ---------------------------------------------------------------- the picture

TEST_CASE(".png draws the density and the curves by kind, with a scale bar", "[png]") {
    const Sample s;
    const Image img = decode(png_of(s.points, s.result, sized(800, 300), "sample"));
    CHECK(img.width == 800);
    CHECK(img.height == 300);
    CHECK(img.count(kOuter) > 100);
    CHECK(img.count(kHole) > 50);
    CHECK(img.count(kOpen) > 20);
    CHECK(img.count(kIsolated) > 10);  // two crosses
    CHECK(img.count(kText) > 20);      // the scale bar
    CHECK(img.count(kWhite) > img.width * img.height / 2);
    // The scale bar sits in the bottom strip, left; nothing else is drawn there.
    std::size_t text_low = 0;
    for (unsigned y = img.height - 20; y < img.height; ++y)
        for (unsigned x = 0; x < img.width / 2; ++x) text_low += img.at(x, y) == kText;
    CHECK(text_low == img.count(kText));
    // y points up: the square's bottom edge (y = 0) is below its top edge (y = 4), the hole in between.
    unsigned first_outer_row = img.height, last_outer_row = 0;
    for (unsigned y = 0; y < img.height; ++y)
        for (unsigned x = 0; x < img.width; ++x)
            if (img.at(x, y) == kOuter) {
                first_outer_row = std::min(first_outer_row, y);
                last_outer_row = y;
            }
    CHECK(last_outer_row - first_outer_row > 100);
}

TEST_CASE(".png without points is a white picture; its height then is the width", "[png]") {
    const Image img = decode(png_of({}, Reconstruction{}, io::WriteOptions{}, "empty"));
    CHECK(img.width == io::kPngDefaultWidth);
    CHECK(img.height == io::kPngDefaultWidth);
    CHECK(img.count(kWhite) == std::size_t{img.width} * img.height);
}

TEST_CASE(".png takes its height from the data's aspect when only the width is given", "[png][size]") {
    std::vector<Point> points;
    SECTION("twice as wide as tall") { points = {{0, 0}, {200, 100}}; }
    SECTION("the whole double range (its width overflows)") { points = {{-1.7e308, -0.85e308}, {1.7e308, 0.85e308}}; }
    const Image img = decode(png_of(points, Reconstruction{}, sized(1000, 0), "aspect"));
    CHECK(img.width == 1000);
    CHECK(img.height > 480);  // half the plot, plus the margins and the scale bar's strip
    CHECK(img.height < 560);
    // A flat line gets a quarter of the width; a vertical one twice the width.
    CHECK(decode(png_of(std::vector<Point>{{0, 1}, {1e6, 1}}, Reconstruction{}, sized(1000, 0), "flat")).height == 250);
    CHECK(decode(png_of(std::vector<Point>{{1, 0}, {1, 1e6}}, Reconstruction{}, sized(1000, 0), "tall")).height == 2000);
}

TEST_CASE(".png maps extreme coordinate ranges onto the whole plot", "[png]") {
    for (const auto& [what, points] : peel::testing::extreme_squares()) {
        INFO(what);
        Reconstruction r;
        add_curve(r.curves, CurveKind::closed, {0, 1, 2, 3}, 0, -1);
        const Image img = decode(png_of(points, r, sized(400, 400), "extreme"));
        unsigned x0 = img.width, x1 = 0, y0 = img.height, y1 = 0;
        for (unsigned y = 0; y < img.height; ++y)
            for (unsigned x = 0; x < img.width; ++x)
                if (img.at(x, y) == kOuter) {
                    x0 = std::min(x0, x);
                    x1 = std::max(x1, x);
                    y0 = std::min(y0, y);
                    y1 = y;
                }
        CHECK(x1 - x0 > 300);  // a square filling the plot's height
        CHECK(y1 - y0 > 300);
        CHECK(std::abs(int(x1 - x0) - int(y1 - y0)) <= 2);
    }
}

TEST_CASE(".png is the same whatever the order or direction of the curves", "[png][determinism]") {
    Sample s;
    const std::string a = png_of(s.points, s.result, io::WriteOptions{}, "order_a");
    Reconstruction reordered;
    for (std::size_t c = s.result.curves.size(); c-- > 0;) {
        const auto v = s.result.curves.vertices(c);
        std::vector<PointId> ids(v.rbegin(), v.rend());
        const CurveInfo& info = s.result.curves.info[c];
        add_curve(reordered.curves, info.kind, ids, info.depth, -1);
    }
    reordered.isolated = {12, 11};
    CHECK(png_of(s.points, reordered, io::WriteOptions{}, "order_b") == a);
}

TEST_CASE(".png marks many isolated points small, and very many not at all", "[png]") {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Point> points(30000);
    for (Point& p : points) p = {u(random), u(random)};
    const auto isolated_pixels = [&](std::size_t n, const std::string& name) {
        Reconstruction r;
        for (std::size_t i = 0; i < n; ++i) r.isolated.push_back(static_cast<PointId>(i));
        return decode(png_of(points, r, sized(400, 400), name)).count(kIsolated);
    };
    const std::size_t crosses = isolated_pixels(io::detail::kPngMaxCrosses, "crosses");
    const std::size_t dots = isolated_pixels(io::detail::kPngMaxCrosses + 1, "dots");
    CHECK(crosses > 5 * io::detail::kPngMaxCrosses);  // crosses of 9 pixels and more
    CHECK(dots <= io::detail::kPngMaxCrosses + 1);    // single pixels (some share one)
    CHECK(dots > io::detail::kPngMaxCrosses / 2);
    CHECK(isolated_pixels(400 * 400 / io::detail::kPngPixelsPerIsolated + 1, "none") == 0);
}

TEST_CASE(".png of dense data stays compact and encodes a failing write as an IoError", "[png][faults]") {
    // 10^6 random points on 4096 x 4096 pixels: MBs, more than AtomicFile buffers, so
    // the write error comes back through libpng's write callback, not only at commit.
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Point> points(1000000);
    for (Point& p : points) p = {u(random), u(random)};
    const std::string bytes = png_of(points, Reconstruction{}, sized(4096, 4096), "dense");
    CHECK(bytes.size() > (std::size_t{3} << 19));
    const Image img = decode(bytes);
    CHECK(img.greys() > 800000);
    if (fs::exists("/dev/full")) {
        CHECK_THROWS_AS(io::write_result("/dev/full", Format::png, points, Reconstruction{}, sized(4096, 4096)),
                        io::IoError);
    }
    const std::string dir = isolated_temp_path("missing") + "/no/such/folder/out.png";
    CHECK_THROWS_AS(io::write_result(dir, Format::png, points, Reconstruction{}, sized(64, 64)), io::IoError);
}

// ---------------------------------------------------------------- the command line

TEST_CASE("peel writes the same .png in memory, on the global path and streaming", "[png][cli][stream]") {
    const std::string input = scene("png_paths", "mixed", 6000, 0.1);
    const std::string out = temp_path("png_paths.png");
    const std::string memory = reconstruct(input, out, "--size 640x480");
    const Image img = decode(memory);
    CHECK(img.width == 640);
    CHECK(img.height == 480);
    CHECK(img.count(kOuter) > 500);
    CHECK(img.count(kHole) > 100);
    CHECK(img.count(kOpen) > 100);
    CHECK(img.count(kIsolated) > 100);
    CHECK(img.count(kText) > 20);
    for (const char* options : {"--tiles 1", "--threads 1", "--stream --block-points 700",
                                "--stream --block-points 2000 --threads 1", "--stream"}) {
        INFO(options);
        CHECK(reconstruct(input, out, std::string("--size 640x480 ") + options) == memory);
    }
    // Standard output: the same bytes.
    const std::string piped = temp_path("png_paths_stdout.png");
    std::string command = shell_quoted(PEEL_BINARY);
    command += " reconstruct " + shell_quoted(input) + " -o - --format png --size 640x480 -q > " + shell_quoted(piped);
    REQUIRE(std::system(command.c_str()) == 0);
    CHECK(read_file(piped) == memory);
    // The default size: 1024 wide, as tall as the data asks.
    const Image big = decode(reconstruct(input, out, "--stream"));
    CHECK(big.width == 1024);
    CHECK(decode(reconstruct(input, out)).height == big.height);
    // Every input point lies under a curve or an isolated point's mark, until there are too many
    // isolated points to mark (40 % outliers on few pixels): the density shade shows them.
    const std::string noisy = scene("png_paths_noisy", "mixed", 40000, 0.4);
    const std::string shaded = reconstruct(noisy, out, "--size 300x200");
    CHECK(decode(shaded).greys() > 300);
    CHECK(decode(shaded).count(kIsolated) == 0);
    CHECK(reconstruct(noisy, out, "--size 300x200 --stream --block-points 5000") == shaded);
}

TEST_CASE("bad --size and --svg-points values are usage errors that write nothing", "[png][cli]") {
    const std::string input = scene("png_bad", "circles", 500);
    for (const std::string& options :
         {std::string("--size 0x100"), std::string("--size -5x5"), std::string("--size 100x"), std::string("--size abc"),
          std::string("--size 40000x100"), std::string("--size 20000x20000"), std::string("--size=800x600x1"),
          std::string("--svg-points some"), std::string("--svg-points ALL"), std::string("--svg-points=")}) {
        for (const char* ext : {"png", "svg"}) {
            const std::string out = temp_path(std::string("png_bad.") + ext);
            fs::remove(out);
            const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(out) + " " + options);
            INFO(options << " " << r.output);
            CHECK(r.exit_code == 2);
            CHECK(r.output.find(options.starts_with("--size") ? "peel: --size: " : "peel: --svg-points: ") !=
                  std::string::npos);
            CHECK_FALSE(fs::exists(out));
        }
    }
    const auto usage = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(temp_path("x.png")) +
                                " --size 0 --stream");
    CHECK(usage.exit_code == 2);
    CHECK(usage.output.find("each side must be 16 to 32768 pixels, got \"0\"") != std::string::npos);
}

TEST_CASE("the options --size and --svg-points warn where the format ignores them, and show in help and the report",
          "[png][cli]") {
    const std::string input = scene("png_warn", "circles", 500);
    const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o " + shell_quoted(temp_path("w.edges")) +
                            " --size 800x600 --svg-points none");
    CHECK(r.exit_code == 0);
    CHECK(r.output.find("warning: --size sizes .png pictures; .edges ignores it") != std::string::npos);
    CHECK(r.output.find("warning: --svg-points applies to .svg; .edges ignores it") != std::string::npos);
    const auto help = run_peel("help reconstruct");
    CHECK(help.output.find("--size WxH|W") != std::string::npos);
    CHECK(help.output.find("(default: 1024)") != std::string::npos);
    CHECK(help.output.find("--svg-points all|sample|none") != std::string::npos);
    CHECK(help.output.find("(default: sample)") != std::string::npos);
    const std::string report = temp_path("png_warn.json");
    reconstruct(input, temp_path("w.png"), "--size 300 --report " + shell_quoted(report));
    CHECK(read_file(report).find("\"size\": \"300\"") != std::string::npos);
    CHECK(decode(read_file(temp_path("w.png"))).width == 300);
}

TEST_CASE("a .png into a full device fails with exit 1 and a message", "[png][cli][faults]") {
    if (!fs::exists("/dev/full")) return;
    const std::string input = scene("png_full", "circles", 2000);
    const auto r = run_peel("reconstruct " + shell_quoted(input) + " -o /dev/full --format png");
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("/dev/full") != std::string::npos);
}

// ---------------------------------------------------------------- .svg points and scale bar

TEST_CASE(".svg --svg-points: all, a sample by default, or none", "[svg][cli]") {
    const std::string input = scene("svg_points", "mixed", 50000, 0.1);
    const std::string out = temp_path("svg_points.svg");
    const std::string sample = reconstruct(input, out);
    const std::string all = reconstruct(input, out, "--svg-points all");
    const std::string none = reconstruct(input, out, "--svg-points none");
    CHECK(reconstruct(input, out, "--svg-points sample") == sample);
    // Dots ("h0" marks) in the points' group: every point, every 3rd (50000 / 20000 rounded up), none;
    // the isolated points (over 500 of them at 10 % outliers) are dots too but in all.
    const std::size_t legend = 2;  // the points' swatch, and the isolated points' when they are dots
    CHECK(occurrences(all, "h0") == 50000 + 1);
    CHECK(occurrences(sample, ">50000 input points (1 in 3 drawn)<") == 1);
    CHECK(occurrences(none, ">50000 input points (not drawn)<") == 1);
    CHECK(occurrences(none, "l6 6m0-6l-6 6") == 0);          // no crosses
    CHECK(occurrences(all, "l6 6m0-6l-6 6") > 500);          // every isolated point a cross
    CHECK(occurrences(sample, "h0") > 16667 + legend);
    CHECK(all.size() > 3 * sample.size() / 2);
    CHECK(none.size() < sample.size());
    CHECK(none.find("input points not drawn") != std::string::npos);
    CHECK(sample.find("isolated points as dots") != std::string::npos);
}

TEST_CASE(".svg keeps small inputs as they were and adds a scale bar", "[svg]") {
    const Sample s;
    const std::string path = isolated_temp_path("svg_scale") + ".svg";
    io::write_result(path, Format::svg, s.points, s.result);
    const std::string text = read_file(path);
    // 23.5 x 10 data units on 952 pixels: a bar of 5 units (about 200 pixels).
    CHECK(occurrences(text, "<line ") == 1);
    CHECK(text.find(">5</text>") != std::string::npos);
    CHECK(occurrences(text, "h0") == 16 + 1);  // every point, and the legend's swatch
    CHECK(occurrences(text, "l6 6m0-6l-6 6") == 2 + 1);
    io::WriteOptions all;
    all.svg_points = io::SvgPoints::all;
    io::write_result(path, Format::svg, s.points, s.result, all);
    CHECK(read_file(path) == text);  // below the sample's limits, sample is all
}
