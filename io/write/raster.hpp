// The pictures (.png, .svg) beyond the writers' shared pieces: the .png raster
// (a density grid of the input points and a grid of the marks drawn over it,
// the layout they share, a scale bar in a built-in font, the rows of palette
// indices the encoder writes), the scale bar's round length, and the picture
// writers that take WriteOptions.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "peel/io/atomic_file.hpp"
#include "peel/io/writers.hpp"
#include "peel/reconstruct.hpp"
#include "peel/types.hpp"

namespace peel::io::detail {

// A scale bar: a round length in data units (1, 2 or 5 times a power of ten),
// its length in pixels and its label ("200", "0.05", "2e6", "5e-7").
struct ScaleBar {
    double length = 0.0;
    double pixels = 0.0;
    std::string label;
};

// The round length nearest (in ratio) to target_pixels at units_per_pixel data
// units a pixel; none (pixels 0) when units_per_pixel is not finite and positive.
ScaleBar scale_bar(double units_per_pixel, double target_pixels);

// The bounding box of finite points, grown a chunk at a time.
struct PictureBounds {
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
    double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
    void add(std::span<const Point> points);
    bool empty() const { return !(x0 <= x1); }
};

// Which mark a pixel shows over the density. Where two meet the higher one
// wins, so the picture does not depend on the order things are drawn in (the
// in-memory and the streaming path draw the same curves in different ways).
enum class PixelLayer : std::uint8_t { none, outer, hole, open, isolated, text };

// The layer a curve is drawn in: outer boundary, hole or open curve.
inline PixelLayer curve_layer(CurveKind kind, int depth) {
    if (kind == CurveKind::open) return PixelLayer::open;
    return depth % 2 != 0 ? PixelLayer::hole : PixelLayer::outer;
}

// Isolated points are red crosses up to kPngMaxCrosses of them, single red
// pixels up to one in kPngPixelsPerIsolated of the picture's pixels, and
// beyond that left to the density shade (at 40 % outliers marks would hide the curves).
constexpr std::size_t kPngMaxCrosses = 500;
constexpr std::uint64_t kPngPixelsPerIsolated = 100;

// The palette: white, kPngGreys greys for the density, then one colour per PixelLayer above none.
constexpr unsigned kPngGreys = 200;
std::vector<std::array<std::uint8_t, 3>> png_palette();

// The picture: memory is O(width x height) (5 bytes a pixel), whatever the points.
class Raster {
public:
    // The layout for points within bounds: width x height pixels (height 0:
    // from the bounds' aspect), a margin, the plot, and a strip for the scale bar below it.
    Raster(const PictureBounds& bounds, unsigned width, unsigned height);

    unsigned width() const { return width_; }
    unsigned height() const { return height_; }

    // Adds points to the density (in parallel for large chunks; integer counts, so in any order).
    void count(std::span<const Point> points);

    // Draws a polyline of n vertices, at(i) the i-th; a closed one back to its first vertex.
    template <class At>
    void draw_curve(std::size_t n, const At& at, bool closed, PixelLayer layer) {
        for (std::size_t i = 0; i + 1 < n; ++i) draw_segment(at(i), at(i + 1), layer);
        if (closed && n > 2) draw_segment(at(n - 1), at(0), layer);
        if (n == 1) draw_segment(at(0), at(0), layer);
    }

    // Sets how isolated points are marked, from how many there are (before mark_isolated).
    void set_isolated_count(std::size_t count);
    // Marks one isolated point as set_isolated_count chose.
    void mark_isolated(const Point& p);

    // Draws the scale bar and fixes the density scale; the rows are final after it.
    void finish();

    // Row y (0 at the top) as palette indices, width() of them.
    void row(unsigned y, std::uint8_t* out) const;

private:
    // One axis: [lo, hi] onto [0, 1], halving first where hi - lo would overflow.
    struct Axis {
        double lo = 0.0, extent = 0.0;
        bool halve = false;
        double unit(double v) const {
            if (!(extent > 0.0)) return 0.5;
            return (halve ? v * 0.5 - lo * 0.5 : v - lo) / extent;
        }
        double factor() const { return halve ? 2.0 : 1.0; }
    };
    struct Pixel {
        double x, y;
    };

    Pixel map(const Point& p) const {
        return {left_ + ax_.unit(p.x) * content_w_, top_ + (1.0 - ay_.unit(p.y)) * content_h_};
    }
    void layout(unsigned width, unsigned height);
    void draw_segment(const Point& a, const Point& b, PixelLayer layer);
    void paint(long x, long y, PixelLayer layer);
    void brush(long x, long y, PixelLayer layer);
    void draw_scale_bar();
    double units_per_pixel() const;

    Axis ax_, ay_;
    bool has_points_ = false;
    unsigned width_ = 0, height_ = 0;
    unsigned margin_ = 0, scale_ = 1, line_ = 1, strip_ = 0;
    double plot_w_ = 0.0, plot_h_ = 0.0;
    double content_w_ = 0.0, content_h_ = 0.0, left_ = 0.0, top_ = 0.0;
    enum class IsolatedMark { cross, pixel, none } isolated_ = IsolatedMark::cross;
    std::vector<std::uint32_t> counts_;  // points per pixel, row-major, top row first
    std::vector<std::uint8_t> layers_;   // PixelLayer per pixel
    double log_reference_ = 0.0;         // log of the count shown darkest
};

// Why a build without libpng writes no .png.
extern const char* const kWithoutPng;

// Encodes the raster as an 8-bit palette PNG into out (zlib level 1). Throws IoError.
void encode_png(AtomicFile& out, const Raster& raster);

// The .png of points (the first input_points of them the input, counted in the
// density; the others vertices of refined curves) and result, at options' size.
void write_png(const std::string& path, std::span<const Point> points, const Reconstruction& result,
               std::size_t input_points, const WriteOptions& options);

// The .svg with options' --svg-points (write_svg draws with the default options).
void write_svg_picture(const std::string& path, std::span<const Point> points, const Reconstruction& result,
                       std::size_t input_points, const WriteOptions& options);

}  // namespace peel::io::detail
