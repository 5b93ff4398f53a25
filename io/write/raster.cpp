// The .png picture: layout, density, curves, isolated points and scale bar on
// a raster of palette indices; the in-memory writer and the streaming one.
// The encoding itself (libpng) is write_png.cpp, or png_missing.cpp without libpng.
#include "write/raster.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <optional>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "peel/io/error.hpp"

namespace peel::io {

namespace detail {

const char* const kWithoutPng =
    "the .png output needs libpng: peel was built without it (install libpng-dev, rerun tools/build.sh)";

namespace {

// Digits, '.', 'e' and '-' in 5 x 7 pixels: one row a byte, the high bit of five on the left.
struct Glyph {
    char c;
    std::uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
};
constexpr int kGlyphW = 5, kGlyphH = 7, kAdvance = 6;

const Glyph* glyph_of(char c) {
    for (const Glyph& g : kFont)
        if (g.c == c) return &g;
    return nullptr;
}

// Counts at or above this are kept in a list for the percentile, below it in a histogram.
constexpr std::uint32_t kHistogramCounts = 1u << 16;
// The count shown darkest: this fraction of the pixels holding points hold no more.
constexpr double kDarkestQuantile = 0.995;
// Counts whose grey level is looked up rather than computed.
constexpr std::uint32_t kLevelTable = 4096;
// Chunks of at least this many points are counted on all threads.
constexpr std::size_t kParallelCount = std::size_t{1} << 16;

// An automatic height: the one wanted (negative: as tall as allowed), within
// [width / 4, 2 width] and the limits.
unsigned automatic_height(unsigned width, double wanted) {
    const std::uint64_t most = std::min<std::uint64_t>({std::uint64_t{2} * width, kPngMaxSide, kPngMaxPixels / width});
    const std::uint64_t least = std::min<std::uint64_t>(most, std::max<std::uint64_t>(kPngMinSide, width / 4));
    if (!(wanted >= 0.0)) return static_cast<unsigned>(most);
    const double h = std::round(wanted);
    if (!(h < double(most))) return static_cast<unsigned>(most);
    return static_cast<unsigned>(std::max<std::uint64_t>(least, static_cast<std::uint64_t>(h)));
}

}  // namespace

ScaleBar scale_bar(double units_per_pixel, double target_pixels) {
    if (!(units_per_pixel > 0.0) || !std::isfinite(units_per_pixel) || !(target_pixels > 0.0)) return {};
    const double want = units_per_pixel * target_pixels;
    if (!(want > 0.0) || !std::isfinite(want)) return {};
    int k = static_cast<int>(std::floor(std::log10(want)));
    int mantissa = 1;
    double best = std::numeric_limits<double>::infinity();
    for (int m : {1, 2, 5, 10}) {
        const double off = std::abs(std::log(double(m) * std::pow(10.0, k) / want));
        if (off < best) {
            best = off;
            mantissa = m;
        }
    }
    if (mantissa == 10) {
        mantissa = 1;
        ++k;
    }
    ScaleBar bar;
    bar.length = double(mantissa) * std::pow(10.0, k);
    bar.pixels = bar.length / units_per_pixel;
    if (!(bar.length > 0.0) || !std::isfinite(bar.length) || !std::isfinite(bar.pixels)) return {};
    const std::string m = std::to_string(mantissa);
    if (k >= 0 && k <= 5) bar.label = m + std::string(static_cast<std::size_t>(k), '0');
    else if (k < 0 && k >= -4) bar.label = "0." + std::string(static_cast<std::size_t>(-k - 1), '0') + m;
    else bar.label = m + "e" + std::to_string(k);
    return bar;
}

void PictureBounds::add(std::span<const Point> points) {
    for (const Point& p : points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
        x0 = std::min(x0, p.x);
        y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x);
        y1 = std::max(y1, p.y);
    }
}

std::vector<std::array<std::uint8_t, 3>> png_palette() {
    std::vector<std::array<std::uint8_t, 3>> palette{{255, 255, 255}};
    for (unsigned i = 0; i < kPngGreys; ++i) {
        const auto g = static_cast<std::uint8_t>(235 - (235 - 90) * i / (kPngGreys - 1));
        palette.push_back({g, g, g});
    }
    // The colours of the .svg: outer boundaries, holes, open curves, isolated points; then text.
    palette.push_back({0x1c, 0x3f, 0x94});
    palette.push_back({0xf0, 0x7f, 0x0a});
    palette.push_back({0x1f, 0x9a, 0x3e});
    palette.push_back({0xd7, 0x19, 0x1c});
    palette.push_back({0x33, 0x33, 0x33});
    return palette;
}

Raster::Raster(const PictureBounds& bounds, unsigned width, unsigned height) {
    has_points_ = !bounds.empty();
    if (has_points_) {
        const auto axis = [](double lo, double hi) {
            Axis a;
            a.lo = lo;
            a.halve = !std::isfinite(hi - lo);
            a.extent = a.halve ? hi * 0.5 - lo * 0.5 : hi - lo;
            return a;
        };
        ax_ = axis(bounds.x0, bounds.x1);
        ay_ = axis(bounds.y0, bounds.y1);
    }
    if (width < kPngMinSide || width > kPngMaxSide || (height != 0 && (height < kPngMinSide || height > kPngMaxSide)) ||
        std::uint64_t{width} * std::max(height, 1u) > kPngMaxPixels)
        throw InvalidOption("size", std::to_string(width) + "x" + std::to_string(height), "out of range",
                            "picture size " + std::to_string(width) + "x" + std::to_string(height) + " out of range");
    if (height == 0) {
        // The layout at a square size gives the margin and the strip; the plot's aspect then gives the height.
        layout(width, width);
        const double ex = ax_.extent, ey = ay_.extent;
        double wanted = double(width);  // no points, or all in one place: square
        if (ex > 0.0) wanted = ey / ex * (ay_.factor() / ax_.factor()) * plot_w_ + 2.0 * margin_ + 1.0 + strip_;
        else if (ey > 0.0) wanted = -1.0;  // a vertical line: as tall as allowed
        height = automatic_height(width, wanted);
    }
    layout(width, height);
    counts_.assign(std::size_t{width_} * height_, 0);
    layers_.assign(std::size_t{width_} * height_, 0);
}

// Margin, scale of the font, width of the lines, the scale bar's strip, and
// the content: the data's box fitted into the plot at its aspect, centred.
void Raster::layout(unsigned width, unsigned height) {
    width_ = width;
    height_ = height;
    const unsigned side = std::min(width, height);
    margin_ = std::max(2u, static_cast<unsigned>(std::lround(0.02 * side)));
    scale_ = std::max(1u, side / 400);
    line_ = std::max(1u, static_cast<unsigned>(std::lround(side / 600.0)));
    strip_ = 9 * scale_;
    // The plot's last pixel is at plot_w_ from its first: u = 1 lands inside it.
    plot_w_ = double(width) - 2.0 * margin_ - 1.0;
    plot_h_ = double(height) - 2.0 * margin_ - 1.0 - strip_;
    if (plot_h_ < 1.0) {
        strip_ = 0;
        plot_h_ = double(height) - 2.0 * margin_ - 1.0;
    }
    const double ex = ax_.extent, ey = ay_.extent;
    content_w_ = content_h_ = 0.0;
    if (ex > 0.0 && ey > 0.0) {
        const double aspect = ey / ex * (ay_.factor() / ax_.factor());
        if (aspect * plot_w_ <= plot_h_) {
            content_w_ = plot_w_;
            content_h_ = aspect * plot_w_;
        } else {
            content_w_ = plot_h_ / aspect;
            content_h_ = plot_h_;
        }
    } else if (ex > 0.0) {
        content_w_ = plot_w_;
    } else if (ey > 0.0) {
        content_h_ = plot_h_;
    }
    left_ = margin_ + (plot_w_ - content_w_) * 0.5;
    top_ = margin_ + (plot_h_ - content_h_) * 0.5;
}

void Raster::count(std::span<const Point> points) {
    if (!has_points_) return;
    const auto add = [&](std::size_t begin, std::size_t end, bool atomic) {
        for (std::size_t i = begin; i < end; ++i) {
            const Point& p = points[i];
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
            const Pixel px = map(p);
            const double fx = std::clamp(std::floor(px.x), 0.0, double(width_ - 1));
            const double fy = std::clamp(std::floor(px.y), 0.0, double(height_ - 1));
            std::uint32_t& c = counts_[static_cast<std::size_t>(fy) * width_ + static_cast<std::size_t>(fx)];
            if (atomic) std::atomic_ref<std::uint32_t>(c).fetch_add(1, std::memory_order_relaxed);
            else ++c;
        }
    };
    if (points.size() < kParallelCount) return add(0, points.size(), false);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 8192),
                      [&](const tbb::blocked_range<std::size_t>& r) { add(r.begin(), r.end(), true); });
}

void Raster::paint(long x, long y, PixelLayer layer) {
    if (x < 0 || y < 0 || x >= long(width_) || y >= long(height_)) return;
    std::uint8_t& l = layers_[std::size_t(y) * width_ + std::size_t(x)];
    l = std::max(l, static_cast<std::uint8_t>(layer));
}

void Raster::brush(long x, long y, PixelLayer layer) {
    const long lo = -(long(line_) - 1) / 2, hi = long(line_) / 2;
    for (long dy = lo; dy <= hi; ++dy)
        for (long dx = lo; dx <= hi; ++dx) paint(x + dx, y + dy, layer);
}

// Bresenham between the pixels of a and b, in one order whichever way the
// curve runs, clipped to the picture grown by a pixel first (the vertices of
// refined curves may lie beyond the input's box).
void Raster::draw_segment(const Point& a0, const Point& b0, PixelLayer layer) {
    if (!has_points_) return;
    const bool swap = b0.x < a0.x || (b0.x == a0.x && b0.y < a0.y);
    const Point& a = swap ? b0 : a0;
    const Point& b = swap ? a0 : b0;
    const Pixel pa = map(a), pb = map(b);
    if (!std::isfinite(pa.x) || !std::isfinite(pa.y) || !std::isfinite(pb.x) || !std::isfinite(pb.y)) return;
    // Liang-Barsky.
    double t0 = 0.0, t1 = 1.0;
    const double dx = pb.x - pa.x, dy = pb.y - pa.y;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {pa.x + 1.0, double(width_) + 1.0 - pa.x, pa.y + 1.0, double(height_) + 1.0 - pa.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0) return;
            continue;
        }
        const double t = q[i] / p[i];
        if (p[i] < 0.0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
    }
    if (t0 > t1) return;
    const double ax = t0 > 0.0 ? pa.x + t0 * dx : pa.x, ay = t0 > 0.0 ? pa.y + t0 * dy : pa.y;
    const double bx = t1 < 1.0 ? pa.x + t1 * dx : pb.x, by = t1 < 1.0 ? pa.y + t1 * dy : pb.y;
    long x = std::lround(std::floor(ax)), y = std::lround(std::floor(ay));
    const long x1 = std::lround(std::floor(bx)), y1 = std::lround(std::floor(by));
    const long sx = x < x1 ? 1 : -1, sy = y < y1 ? 1 : -1;
    const long ddx = std::abs(x1 - x), ddy = -std::abs(y1 - y);
    long err = ddx + ddy;
    for (;;) {
        brush(x, y, layer);
        if (x == x1 && y == y1) break;
        const long e2 = 2 * err;
        if (e2 >= ddy) {
            err += ddy;
            x += sx;
        }
        if (e2 <= ddx) {
            err += ddx;
            y += sy;
        }
    }
}

void Raster::set_isolated_count(std::size_t count) {
    if (count <= kPngMaxCrosses) isolated_ = IsolatedMark::cross;
    else if (count <= std::uint64_t{width_} * height_ / kPngPixelsPerIsolated) isolated_ = IsolatedMark::pixel;
    else isolated_ = IsolatedMark::none;
}

void Raster::mark_isolated(const Point& p) {
    if (!has_points_ || isolated_ == IsolatedMark::none || !std::isfinite(p.x) || !std::isfinite(p.y)) return;
    const Pixel px = map(p);
    const long x = std::lround(std::floor(std::clamp(px.x, -1.0, double(width_))));
    const long y = std::lround(std::floor(std::clamp(px.y, -1.0, double(height_))));
    if (isolated_ == IsolatedMark::pixel) return brush(x, y, PixelLayer::isolated);
    const long arm = 2 * long(scale_);
    for (long k = -arm; k <= arm; ++k) {
        brush(x + k, y + k, PixelLayer::isolated);
        brush(x + k, y - k, PixelLayer::isolated);
    }
}

double Raster::units_per_pixel() const {
    if (content_w_ > 0.0) return ax_.extent / content_w_ * ax_.factor();
    if (content_h_ > 0.0) return ay_.extent / content_h_ * ay_.factor();
    return 0.0;
}

// Bottom left, under the plot: the bar with a tick at each end, its length to the right of it.
void Raster::draw_scale_bar() {
    if (!has_points_ || strip_ == 0) return;
    const ScaleBar bar = scale_bar(units_per_pixel(), plot_w_ / 5.0);
    if (!(bar.pixels >= 1.0)) return;
    const long s = long(scale_), len = std::lround(bar.pixels);
    const long label_w = long(bar.label.size()) * kAdvance * s - s;
    const long x0 = long(margin_), top = long(height_) - long(margin_) - kGlyphH * s;
    if (x0 + len + 3 * s + label_w > long(width_) - long(margin_)) return;
    for (long y = top + 3 * s; y < top + 4 * s; ++y)
        for (long x = x0; x <= x0 + len; ++x) paint(x, y, PixelLayer::text);
    for (long y = top + s; y < top + 6 * s; ++y)
        for (long k = 0; k < s; ++k) {
            paint(x0 + k, y, PixelLayer::text);
            paint(x0 + len - k, y, PixelLayer::text);
        }
    long x = x0 + len + 3 * s;
    for (char c : bar.label) {
        if (const Glyph* g = glyph_of(c))
            for (int r = 0; r < kGlyphH; ++r)
                for (int col = 0; col < kGlyphW; ++col)
                    if (g->rows[r] & (0x10 >> col))
                        for (long dy = 0; dy < s; ++dy)
                            for (long dx = 0; dx < s; ++dx) paint(x + col * s + dx, top + r * s + dy, PixelLayer::text);
        x += kAdvance * s;
    }
}

// The darkest count: a high percentile of the counts of the pixels that hold
// points, so that a few piles of duplicates do not wash the rest out.
void Raster::finish() {
    draw_scale_bar();
    std::vector<std::uint64_t> histogram(kHistogramCounts, 0);
    std::vector<std::uint32_t> large;
    std::uint64_t held = 0;
    for (std::uint32_t c : counts_) {
        if (c == 0) continue;
        ++held;
        if (c < kHistogramCounts) ++histogram[c];
        else large.push_back(c);
    }
    std::uint32_t reference = 1;
    if (held > 0) {
        const auto rank = static_cast<std::uint64_t>(kDarkestQuantile * double(held - 1));
        std::uint64_t below = 0;
        std::uint32_t c = 1;
        while (c < kHistogramCounts && below + histogram[c] <= rank) below += histogram[c++];
        if (c < kHistogramCounts) {
            reference = c;
        } else {
            const auto k = static_cast<std::ptrdiff_t>(rank - below);
            std::nth_element(large.begin(), large.begin() + k, large.end());
            reference = large[static_cast<std::size_t>(k)];
        }
    }
    log_reference_ = std::log(double(reference));
}

void Raster::row(unsigned y, std::uint8_t* out) const {
    const auto level = [&](std::uint32_t c) -> std::uint8_t {
        if (!(log_reference_ > 0.0)) return kPngGreys;
        const double t = std::min(1.0, std::log(double(c)) / log_reference_);
        return static_cast<std::uint8_t>(1 + static_cast<unsigned>(t * (kPngGreys - 1)));
    };
    std::array<std::uint8_t, 64> small{};  // levels of the counts below 64
    for (std::uint32_t c = 1; c < small.size(); ++c) small[c] = level(c);
    const std::size_t at = std::size_t{y} * width_;
    for (unsigned x = 0; x < width_; ++x) {
        const std::uint8_t l = layers_[at + x];
        const std::uint32_t c = counts_[at + x];
        if (l != 0) out[x] = static_cast<std::uint8_t>(kPngGreys + l);
        else if (c == 0) out[x] = 0;
        else out[x] = c < small.size() ? small[c] : level(c);
    }
}

void write_png(const std::string& path, std::span<const Point> points, const Reconstruction& result,
               std::size_t input_points, const WriteOptions& options) {
    if (!png_available()) throw IoError(path, 0, kWithoutPng);
    const std::span<const Point> input = points.first(std::min(input_points, points.size()));
    PictureBounds bounds;
    bounds.add(input);
    AtomicFile out(path);
    Raster raster(bounds, options.width, options.height);
    raster.count(input);
    const Curves& curves = result.curves;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const auto ids = curves.vertices(c);
        const CurveInfo& info = curves.info[c];
        raster.draw_curve(ids.size(), [&](std::size_t i) { return points[ids[i]]; }, info.kind == CurveKind::closed,
                          curve_layer(info.kind, info.depth));
    }
    raster.set_isolated_count(result.isolated.size());
    for (PointId id : result.isolated) raster.mark_isolated(points[id]);
    raster.finish();
    encode_png(out, raster);
    out.commit();
}

}  // namespace detail

std::pair<unsigned, unsigned> parse_picture_size(std::string_view text) {
    const auto bad = [&](const std::string& why) {
        return InvalidOption("--size", std::string(text), why,
                             "--size: " + why + ", got \"" + std::string(text) + "\"");
    };
    const std::size_t x = text.find_first_of("xX");
    const auto side = [&](std::string_view digits) {
        unsigned long long v = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        if (digits.empty() || ec == std::errc::invalid_argument || end != digits.data() + digits.size() ||
            digits.front() == '+' || digits.front() == '-')
            throw bad("expected WxH or W in pixels (e.g. 1920x1080, or 1024 for a height from the data)");
        if (ec == std::errc::result_out_of_range || v < kPngMinSide || v > kPngMaxSide)
            throw bad("each side must be " + std::to_string(kPngMinSide) + " to " + std::to_string(kPngMaxSide) +
                      " pixels");
        return static_cast<unsigned>(v);
    };
    const unsigned width = side(text.substr(0, x));
    const unsigned height = x == std::string_view::npos ? 0 : side(text.substr(x + 1));
    if (std::uint64_t{width} * (height == 0 ? kPngMinSide : height) > kPngMaxPixels)
        throw bad("at most " + std::to_string(kPngMaxPixels) + " pixels in all (16384x16384)");
    return {width, height};
}

// The streaming run's picture: see the class comment in writers.hpp.
struct PngStreamWriter::Impl {
    AtomicFile file;
    WriteOptions options;
    detail::PictureBounds bounds;
    std::optional<detail::Raster> raster;
    int pass = 0;

    Impl(std::string path, const WriteOptions& o) : file(std::move(path), false, o.spool_dir), options(o) {}
    detail::Raster& picture() {
        if (!raster) raster.emplace(bounds, options.width, options.height);
        return *raster;
    }
};

namespace {

// Throws unless this peel has libpng; before the output is created.
std::string checked_png(std::string path) {
    if (!png_available()) throw IoError(path, 0, detail::kWithoutPng);
    return path;
}

}  // namespace

PngStreamWriter::PngStreamWriter(std::string path, const WriteOptions& options)
    : impl_(std::make_unique<Impl>(checked_png(std::move(path)), options)) {}

PngStreamWriter::~PngStreamWriter() = default;

// The streaming path's first pass finds its bounds and block grid, the second
// spills the points into blocks: the picture's bounds must be known before a
// point is counted, so the first pass gives the bounds (as it does the
// engine's) and the second the density. A run that falls back to memory scans
// a third time, which is not counted again.
void PngStreamWriter::add_points(std::span<const Point> points) {
    if (impl_->pass == 0) impl_->bounds.add(points);
    else if (impl_->pass == 1) impl_->picture().count(points);
}

void PngStreamWriter::end_pass() {
    if (impl_->pass == 0) impl_->picture();
    ++impl_->pass;
}

void PngStreamWriter::draw(const StreamedCurves& curves) {
    detail::Raster& raster = impl_->picture();
    curves.for_each_curve([&](std::size_t, const StreamedCurves::Curve& c) {
        raster.draw_curve(c.xy.size(), [&](std::size_t i) { return c.xy[i]; }, c.kind == CurveKind::closed,
                          detail::curve_layer(c.kind, c.depth));
    });
    raster.set_isolated_count(curves.isolated());
    curves.for_each_isolated([&](std::span<const PointId>, std::span<const Point> xy) {
        for (const Point& p : xy) raster.mark_isolated(p);
    });
}

void PngStreamWriter::commit() {
    detail::Raster& raster = impl_->picture();
    raster.finish();
    detail::encode_png(impl_->file, raster);
    impl_->file.commit();
}

}  // namespace peel::io
