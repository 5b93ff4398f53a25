// The .svg format: a picture of the input points and the reconstructed curves.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "write/raster.hpp"
#include "write/writers_internal.hpp"

namespace peel::io::detail {

namespace {

constexpr double kWidth = 1000.0;          // picture width in pixels
constexpr double kMargin = 24.0;           // blank border around the plot
constexpr double kMaxPlotHeight = 1400.0;  // tall inputs are scaled down to this
constexpr double kMinPlotHeight = 160.0;   // flat inputs still get this much room
constexpr double kLegendHeight = 36.0;     // strip below the plot
constexpr std::size_t kMarksPerPath = 4000;

constexpr std::string_view kDotColor = "#8c8c8c";
constexpr std::string_view kOuterColor = "#1c3f94";
constexpr std::string_view kHoleColor = "#f07f0a";
constexpr std::string_view kOpenColor = "#1f9a3e";
constexpr std::string_view kIsolatedColor = "#d7191c";

// Mark shapes drawn after "M x y": a zero-length round-capped dot, and a cross.
constexpr std::string_view kDotShape = "h0";
constexpr std::string_view kCrossShape = "l6 6m0-6l-6 6";

// Which style a curve is drawn in.
enum class Layer { outer, hole, open };

// The bounding box of the finite input points (all zero when there are none).
struct Box {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};

// Computes the bounding box of the finite points.
Box box_of(std::span<const Point> points) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Box b{inf, inf, -inf, -inf};
    for (const Point& p : points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
        b = Box{std::min(b.x0, p.x), std::min(b.y0, p.y), std::max(b.x1, p.x), std::max(b.y1, p.y)};
    }
    return b.x0 <= b.x1 ? b : Box{};
}

// Maps one axis [lo, hi] onto [0, 1]; halves first where hi - lo would overflow.
class UnitAxis {
public:
    UnitAxis(double lo, double hi)
        : lo_(lo), halve_(!std::isfinite(hi - lo)), extent_(halve_ ? hi * 0.5 - lo * 0.5 : hi - lo) {}
    // Where v lies in [0, 1]; the middle on a zero-size axis. Never overflows.
    double operator()(double v) const {
        if (!(extent_ > 0.0)) return 0.5;
        return (halve_ ? v * 0.5 - lo_ * 0.5 : v - lo_) / extent_;
    }
    // The true extent is extent() * factor(); both are finite.
    double extent() const { return extent_; }
    double factor() const { return halve_ ? 2.0 : 1.0; }

private:
    double lo_;
    bool halve_;
    double extent_;
};

// Content width and height in pixels: the plot width, or less for tall inputs.
std::pair<double, double> content_size(const UnitAxis& ux, const UnitAxis& uy) {
    const double plot_w = kWidth - 2.0 * kMargin;
    if (ux.extent() == 0.0) return {0.0, uy.extent() == 0.0 ? 0.0 : kMaxPlotHeight};
    const double aspect = uy.extent() / ux.extent() * (uy.factor() / ux.factor());
    if (aspect * plot_w <= kMaxPlotHeight) return {plot_w, aspect * plot_w};
    return {kMaxPlotHeight / aspect, kMaxPlotHeight};
}

// Maps input coordinates to pixels (y up), centring the content in the plot area.
class PixelMap {
public:
    explicit PixelMap(const Box& b) : ux_(b.x0, b.x1), uy_(b.y0, b.y1) {
        std::tie(content_w_, content_h_) = content_size(ux_, uy_);
        plot_h_ = std::max(content_h_, kMinPlotHeight);
        left_ = kMargin + (kWidth - 2.0 * kMargin - content_w_) * 0.5;
        top_ = kMargin + (plot_h_ - content_h_) * 0.5;
    }
    double x(double v) const { return left_ + ux_(v) * content_w_; }
    double y(double v) const { return top_ + (1.0 - uy_(v)) * content_h_; }
    double height() const { return plot_h_ + 2.0 * kMargin + kLegendHeight; }
    // Data units a pixel (0 when everything is at one place).
    double units_per_pixel() const {
        if (content_w_ > 0.0) return ux_.extent() / content_w_ * ux_.factor();
        if (content_h_ > 0.0) return uy_.extent() / content_h_ * uy_.factor();
        return 0.0;
    }
    // Top edge of the legend strip.
    double legend_top() const { return plot_h_ + 1.5 * kMargin; }

private:
    UnitAxis ux_, uy_;
    double content_w_ = 0.0, content_h_ = 0.0, plot_h_ = 0.0, left_ = 0.0, top_ = 0.0;
};

// What the picture shows, for the legend and the title.
struct Counts {
    std::size_t layer[3] = {0, 0, 0};  // outer, hole, open
    std::size_t isolated = 0;
    std::size_t points = 0;
    std::size_t stride = 1;  // every stride-th input point is drawn (none when 0)
    std::size_t drawn = 0;
    bool crosses = true;              // isolated points as crosses, else as small dots
    std::size_t isolated_stride = 1;  // every isolated_stride-th isolated point is drawn
};

// The layer curve c is drawn in.
Layer layer_of(const Curves& curves, std::size_t c) {
    if (curves.info[c].kind == CurveKind::open) return Layer::open;
    return is_hole(curves, c) ? Layer::hole : Layer::outer;
}

// ceil(n / most), at least 1.
std::size_t stride_for(std::size_t n, std::size_t most) { return std::max<std::size_t>(1, (n + most - 1) / most); }

// Counts curves per layer, isolated points, and what --svg-points draws of the points.
Counts count_shapes(std::span<const Point> points, const Reconstruction& result, SvgPoints mode) {
    Counts n;
    for (std::size_t c = 0; c < result.curves.size(); ++c) ++n.layer[static_cast<int>(layer_of(result.curves, c))];
    n.isolated = result.isolated.size();
    n.points = points.size();
    n.stride = mode == SvgPoints::all ? 1 : mode == SvgPoints::none ? 0 : stride_for(n.points, kSvgSampleDots);
    n.drawn = n.stride == 0 ? 0 : (n.points + n.stride - 1) / n.stride;
    n.crosses = mode == SvgPoints::all || n.isolated <= kSvgMaxCrosses;
    n.isolated_stride = n.crosses ? 1 : stride_for(n.isolated, kSvgSampleDots);
    return n;
}

// Writes a pixel coordinate with at most two decimals ("12.5", not "12.50").
void write_px(AtomicFile& out, double v) {
    char text[64];
    if (!std::isfinite(v)) v = 0.0;
    char* end = std::to_chars(text, text + sizeof text, v, std::chars_format::fixed, 2).ptr;
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
    out.write(std::string_view(text, static_cast<std::size_t>(end - text)));
}

// Writes "<name>=\"v\"" with a leading space.
void write_attr(AtomicFile& out, std::string_view name, double v) {
    out.write(" ");
    out.write(name);
    out.write("=\"");
    write_px(out, v);
    out.write("\"");
}

// Writes one curve as a <polygon> (closed) or <polyline> (open) element. A
// vertex within step pixels (in x and in y) of the last one written is left
// out, but the curve's last vertex: dense curves (10^5 points and more) shrink
// to what the picture can show.
void write_curve(AtomicFile& out, const PixelMap& map, std::span<const Point> points,
                 std::span<const PointId> ids, bool closed, double step) {
    out.write(closed ? "<polygon points=\"" : "<polyline points=\"");
    double last_x = 0.0, last_y = 0.0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const double x = map.x(points[ids[i]].x), y = map.y(points[ids[i]].y);
        if (i > 0 && i + 1 < ids.size() && std::abs(x - last_x) < step && std::abs(y - last_y) < step) continue;
        if (i > 0) out.write(" ");
        write_px(out, x);
        out.write(",");
        write_px(out, y);
        last_x = x;
        last_y = y;
    }
    out.write("\"/>\n");
}

// Writes every curve of one layer inside a <g> carrying the layer's stroke.
void write_layer(AtomicFile& out, const PixelMap& map, std::span<const Point> points, const Curves& curves,
                 Layer layer, std::string_view color, double step) {
    out.write("<g fill=\"none\" stroke=\"");
    out.write(color);
    out.write("\" stroke-width=\"1.2\" stroke-linejoin=\"round\" stroke-linecap=\"round\">\n");
    for (std::size_t c = 0; c < curves.size(); ++c)
        if (layer_of(curves, c) == layer) write_curve(out, map, points, curves.vertices(c), layer != Layer::open, step);
    out.write("</g>\n");
}

// Writes a mark (shape drawn from "M x-offset y-offset") at each point of ids,
// kMarksPerPath marks per <path> element.
void write_marks(AtomicFile& out, const PixelMap& map, std::span<const Point> points,
                 std::span<const PointId> ids, double offset, std::string_view shape) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (i % kMarksPerPath == 0) out.write(i > 0 ? "\"/>\n<path d=\"" : "<path d=\"");
        out.write("M");
        write_px(out, map.x(points[ids[i]].x) - offset);
        out.write(" ");
        write_px(out, map.y(points[ids[i]].y) - offset);
        out.write(shape);
    }
    if (!ids.empty()) out.write("\"/>\n");
}

// Writes the input points as faint dots, every stride-th one when there are many.
void write_dots(AtomicFile& out, const PixelMap& map, std::span<const Point> points, const Counts& n) {
    if (n.stride == 0) return;
    std::vector<PointId> ids;
    ids.reserve(n.drawn);
    for (std::size_t i = 0; i < points.size(); i += n.stride) ids.push_back(static_cast<PointId>(i));
    out.write("<g fill=\"none\" stroke=\"");
    out.write(kDotColor);
    out.write(n.drawn > 20000 ? "\" stroke-opacity=\"0.5\" stroke-width=\"1.4\""
                              : "\" stroke-opacity=\"0.6\" stroke-width=\"2.6\"");
    out.write(" stroke-linecap=\"round\">\n");
    write_marks(out, map, points, ids, 0.0, kDotShape);
    out.write("</g>\n");
}

// Writes the isolated points as red crosses, or (many of them) as small red dots, every isolated_stride-th.
void write_isolated(AtomicFile& out, const PixelMap& map, std::span<const Point> points,
                    std::span<const PointId> isolated, const Counts& n) {
    out.write("<g fill=\"none\" stroke=\"");
    out.write(kIsolatedColor);
    if (n.crosses) {
        out.write("\" stroke-width=\"1.5\" stroke-linecap=\"round\">\n");
        write_marks(out, map, points, isolated, 3.0, kCrossShape);
    } else {
        out.write("\" stroke-width=\"2.2\" stroke-linecap=\"round\">\n");
        std::vector<PointId> ids;
        for (std::size_t i = 0; i < isolated.size(); i += n.isolated_stride) ids.push_back(isolated[i]);
        write_marks(out, map, points, ids, 0.0, kDotShape);
    }
    out.write("</g>\n");
}

// Writes the scale bar at the top right, over the margin: a round length
// (1, 2 or 5 times a power of ten) about a fifth of the plot's width, labelled.
void write_scale_bar(AtomicFile& out, const PixelMap& map) {
    const ScaleBar bar = scale_bar(map.units_per_pixel(), (kWidth - 2.0 * kMargin) / 5.0);
    if (!(bar.pixels >= 1.0) || bar.pixels > kWidth - 2.0 * kMargin) return;
    const double x1 = kWidth - kMargin, x0 = x1 - bar.pixels, y = kMargin * 0.5;
    out.write("<g stroke=\"#333333\" stroke-width=\"1.5\" fill=\"none\">\n<line");
    write_attr(out, "x1", x0);
    write_attr(out, "y1", y);
    write_attr(out, "x2", x1);
    write_attr(out, "y2", y);
    out.write("/>\n<path d=\"M");
    write_px(out, x0);
    out.write(" ");
    write_px(out, y - 4.0);
    out.write("v8M");
    write_px(out, x1);
    out.write(" ");
    write_px(out, y - 4.0);
    out.write("v8\"/>\n</g>\n<text");
    write_attr(out, "x", x0 - 6.0);
    write_attr(out, "y", y + 4.5);
    out.write(" font-family=\"sans-serif\" font-size=\"13\" fill=\"#333333\" text-anchor=\"end\">");
    out.write(bar.label);
    out.write("</text>\n");
}

// "1 hole", "3 holes".
std::string counted(std::size_t n, std::string_view one, std::string_view many) {
    return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

// The counted labels the legend and the title share: outer, hole, open, isolated, points.
std::array<std::string, 5> labels_of(const Counts& n) {
    return {counted(n.layer[0], "outer boundary", "outer boundaries"), counted(n.layer[1], "hole", "holes"),
            counted(n.layer[2], "open curve", "open curves"),
            counted(n.isolated, "isolated point", "isolated points"),
            counted(n.points, "input point", "input points")};
}

// One legend entry: a swatch drawn from its start point, and a label.
struct LegendEntry {
    std::string label;
    std::string_view color;
    double width;            // stroke width of the swatch
    double dx, dy;           // swatch start relative to the entry's left middle
    std::string_view shape;  // path after "M start"
};

// Writes one legend entry at (x, y) and returns the x of the next one.
double write_entry(AtomicFile& out, const LegendEntry& e, double x, double y) {
    out.write("<path d=\"M");
    write_px(out, x + e.dx);
    out.write(" ");
    write_px(out, y + e.dy);
    out.write(e.shape);
    out.write("\" fill=\"none\" stroke-linecap=\"round\" stroke=\"");
    out.write(e.color);
    out.write("\"");
    write_attr(out, "stroke-width", e.width);
    out.write("/>\n<text");
    write_attr(out, "x", x + 28.0);
    write_attr(out, "y", y + 4.5);
    out.write(">");
    out.write(e.label);
    out.write("</text>\n");
    return x + 28.0 + 7.0 * static_cast<double>(e.label.size()) + 18.0;
}

// Writes the legend strip: a rule, then one entry per layer with its count.
void write_legend(AtomicFile& out, const PixelMap& map, const Counts& n) {
    const double top = map.legend_top();
    out.write("<g font-family=\"sans-serif\" font-size=\"13\" fill=\"#333333\">\n<path d=\"M");
    write_px(out, kMargin);
    out.write(" ");
    write_px(out, top);
    out.write("H");
    write_px(out, kWidth - kMargin);
    out.write("\" stroke=\"#dddddd\" stroke-width=\"1\"/>\n");
    const auto labels = labels_of(n);
    const auto note = [](std::size_t stride) {
        return stride == 0 ? std::string(" (not drawn)")
                           : stride == 1 ? std::string() : " (1 in " + std::to_string(stride) + " drawn)";
    };
    const LegendEntry isolated = n.crosses ? LegendEntry{labels[3], kIsolatedColor, 1.5, 8.0, -3.0, kCrossShape}
                                           : LegendEntry{labels[3] + note(n.isolated_stride), kIsolatedColor, 2.2,
                                                         11.0, 0.0, kDotShape};
    const LegendEntry entries[] = {
        {labels[0], kOuterColor, 2.0, 0.0, 0.0, "h22"},
        {labels[1], kHoleColor, 2.0, 0.0, 0.0, "h22"},
        {labels[2], kOpenColor, 2.0, 0.0, 0.0, "h22"},
        isolated,
        {labels[4] + note(n.stride), kDotColor, 3.0, 17.0, 0.0, kDotShape},
    };
    double x = kMargin;
    for (const LegendEntry& e : entries) x = write_entry(out, e, x, top + kLegendHeight * 0.5);
    out.write("</g>\n");
}

// Writes the XML prolog, the <svg> element, its <title> and the white background.
void write_header(AtomicFile& out, const PixelMap& map, const Counts& n) {
    out.write("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"");
    write_attr(out, "width", kWidth);
    write_attr(out, "height", map.height());
    out.write(" viewBox=\"0 0 ");
    write_px(out, kWidth);
    out.write(" ");
    write_px(out, map.height());
    out.write("\">\n<title>peel reconstruction: ");
    const auto labels = labels_of(n);
    out.write(labels[4] + ", " + labels[0] + ", " + labels[1] + ", " + labels[2] + ", " + labels[3]);
    if (n.stride > 1)
        out.write("; dots show 1 in " + std::to_string(n.stride) + " input points (" + std::to_string(n.drawn) +
                  " of " + std::to_string(n.points) + ")");
    if (n.stride == 0) out.write("; input points not drawn");
    if (!n.crosses)
        out.write("; isolated points as dots" +
                  (n.isolated_stride > 1 ? ", 1 in " + std::to_string(n.isolated_stride) : std::string()));
    out.write("</title>\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n");
}

}  // namespace

// Draws the points and curves: dots below, curves by layer, isolated points, legend and scale bar on top.
void write_svg_picture(const std::string& path, std::span<const Point> points, const Reconstruction& result,
                       std::size_t input_points, const WriteOptions& options) {
    const std::span<const Point> input = points.first(std::min(input_points, points.size()));
    const PixelMap map(box_of(input));
    const Counts n = count_shapes(input, result, options.svg_points);
    AtomicFile out(path);
    write_header(out, map, n);
    write_dots(out, map, input, n);
    // Every vertex with --svg-points all; else those a quarter pixel from the last one drawn.
    const double step = options.svg_points == SvgPoints::all ? 0.0 : 0.25;
    write_layer(out, map, points, result.curves, Layer::outer, kOuterColor, step);
    write_layer(out, map, points, result.curves, Layer::hole, kHoleColor, step);
    write_layer(out, map, points, result.curves, Layer::open, kOpenColor, step);
    write_isolated(out, map, points, result.isolated, n);
    write_legend(out, map, n);
    write_scale_bar(out, map);
    out.write("</svg>\n");
    out.commit();
}

void write_svg(const std::string& path, std::span<const Point> points, const Reconstruction& result,
               std::size_t input_points) {
    write_svg_picture(path, points, result, input_points, WriteOptions{});
}

}  // namespace peel::io::detail
