// libFuzzer target: decodes the bytes into a small point set, reconstructs it
// on the global path, on the tiled path at tiny tile sizes and several thread
// counts, and on the streaming path with blocks of a few points, and aborts
// when a result breaks an invariant or differs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "peel/delaunay.hpp"
#include "peel/io/error.hpp"
#include "peel/io/text_reader.hpp"
#include "peel/reconstruct.hpp"
#include "peel/stream.hpp"
#include "retained_delaunay.hpp"

namespace {

using peel::Edge;
using peel::Point;
using peel::PointId;
using peel::Reconstruction;

// Most points decoded from one input: keeps every execution fast.
constexpr std::size_t kMaxPoints = 400;

// Reads the fuzz bytes front to back; zeros once they run out.
class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    bool empty() const { return pos_ >= size_; }
    // The bytes not read yet, as text; consumes them.
    std::string_view rest() {
        const std::size_t from = std::min(pos_, size_);
        pos_ = size_;
        return {reinterpret_cast<const char*>(data_) + from, size_ - from};
    }
    std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
    std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
    std::int16_t i16() { return static_cast<std::int16_t>(u8() | (u8() << 8)); }
    double f64() {
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits |= std::uint64_t{u8()} << (8 * i);
        double value;
        std::memcpy(&value, &bits, sizeof value);
        return value;
    }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

// Appends (x, y) unless it is not finite (the API takes finite points only).
void add(std::vector<Point>& points, double x, double y) {
    if (std::isfinite(x) && std::isfinite(y)) points.push_back(Point{x, y});
}

// The first kMaxPoints points of a text point file (none when it does not parse).
std::vector<Point> text_points(std::string_view text) {
    std::vector<Point> points;
    try {
        points = peel::io::parse_text_points(text, "fuzz-input");
    } catch (const peel::io::IoError&) {
        return {};
    }
    points.resize(std::min(points.size(), kMaxPoints));
    return points;
}

// Decodes the bytes into points in one of several shapes chosen by the first
// byte, so lattices, duplicates, collinear sets and extreme scales all occur.
// Mode 6 reads the rest as a text point file: the seeds are generated scenes.
std::vector<Point> decode(Bytes& in) {
    const int mode = in.u8() % 7;
    const std::uint8_t param = in.u8();
    if (mode == 6) return text_points(in.rest());
    std::vector<Point> points;
    while (!in.empty() && points.size() < kMaxPoints) {
        switch (mode) {
            case 0: {  // small integers: cocircular, equal lengths
                const double x = in.i8(), y = in.i8();
                add(points, x, y);
                break;
            }
            case 1: {  // a 16 x 16 lattice, one byte a point: many duplicates
                const std::uint8_t b = in.u8();
                add(points, b & 15, b >> 4);
                break;
            }
            case 2: {  // all on one line through the origin
                const double t = in.i8();
                add(points, t * ((param & 15) - 7), t * ((param >> 4) - 7));
                break;
            }
            case 3: {  // integers scaled by 2^-1040 .. 2^1000: tiny and huge coordinates
                const int exponent = int(param) * 8 - 1040;
                const double x = in.i16(), y = in.i16();
                add(points, std::ldexp(x, exponent), std::ldexp(y, exponent));
                break;
            }
            case 4: {  // any finite doubles
                const double x = in.f64(), y = in.f64();
                add(points, x, y);
                break;
            }
            default: {  // a dense cluster among far-apart points: most tiles empty
                const double x = in.i8(), y = in.i8();
                const double scale[4] = {1.0, 1.0 / 64, 1024.0, 1048576.0};
                const double s = scale[in.u8() & 3];
                add(points, x * s, y * s);
                break;
            }
        }
    }
    return points;
}

// Aborts with a failed condition.
void require(bool condition) {
    if (!condition) std::abort();
}

// The edges walked by the curves, each ordered, sorted.
std::vector<Edge> curve_edges(const peel::Curves& curves) {
    std::vector<Edge> walked;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const auto ids = curves.vertices(c);
        const bool closed = curves.info[c].kind == peel::CurveKind::closed;
        require(ids.size() >= (closed ? 3u : 2u));
        for (std::size_t i = 0; i + 1 < ids.size(); ++i) walked.push_back(peel::make_edge(ids[i], ids[i + 1]));
        if (closed) walked.push_back(peel::make_edge(ids.back(), ids.front()));
    }
    std::sort(walked.begin(), walked.end());
    return walked;
}

// The ids that repeat the coordinates of a smaller id, ascending.
std::vector<PointId> expected_duplicates(std::span<const Point> points) {
    std::map<std::pair<double, double>, PointId> first;
    std::vector<PointId> duplicates;
    for (PointId i = 0; i < points.size(); ++i)
        if (!first.emplace(std::make_pair(points[i].x, points[i].y), i).second) duplicates.push_back(i);
    return duplicates;
}

// Aborts unless r satisfies docs/design.md, Semantics: valid sorted Delaunay edges (of the
// points the final Steps 1-2 ran on) of degree <= 2 away from duplicates,
// curves that cover exactly the edges, the isolated points.
void check_invariants(std::span<const Point> points, const Reconstruction& r) {
    require(std::is_sorted(r.edges.begin(), r.edges.end()));
    require(std::adjacent_find(r.edges.begin(), r.edges.end()) == r.edges.end());
    require(r.duplicates == expected_duplicates(points));
    std::vector<char> duplicate(points.size(), 0);
    for (PointId d : r.duplicates) duplicate[d] = 1;
    std::vector<int> degree(points.size(), 0);
    for (const Edge& e : r.edges) {
        require(e.a < e.b && e.b < points.size() && !duplicate[e.a] && !duplicate[e.b]);
        require(++degree[e.a] <= 2 && ++degree[e.b] <= 2);
    }
    const std::vector<Edge> dt = peel::testing::retained_delaunay_edges(points, r);
    require(std::includes(dt.begin(), dt.end(), r.edges.begin(), r.edges.end()));
    require(curve_edges(r.curves) == r.edges);
    std::vector<PointId> isolated;
    for (PointId i = 0; i < points.size(); ++i)
        if (degree[i] == 0 && !duplicate[i]) isolated.push_back(i);
    require(r.isolated == isolated);
}

// Aborts unless two runs agree on everything but timings and tiling counts.
void check_same(const Reconstruction& a, const Reconstruction& b) {
    require(a.edges == b.edges && a.curves.ids == b.curves.ids && a.isolated == b.isolated &&
            a.duplicates == b.duplicates && a.curves.info.size() == b.curves.info.size());
    for (std::size_t c = 0; c < a.curves.info.size(); ++c) {
        const peel::CurveInfo &l = a.curves.info[c], &r = b.curves.info[c];
        require(l.kind == r.kind && l.first == r.first && l.count == r.count && l.depth == r.depth &&
                l.parent == r.parent);
    }
    require(a.stats.input == b.stats.input && a.stats.edges == b.stats.edges && a.stats.curves == b.stats.curves);
}

// The tiled runs compared with the global one: tiny tiles and several thread counts.
// Options for `--tiles tiles --threads threads --tile-points tile_points`.
peel::Options run_options(unsigned tiles, unsigned threads, std::size_t tile_points) {
    peel::Options options;
    peel::set_tiles(options, tiles);
    options.threads = threads;
    options.tile_points = tile_points;
    return options;
}

const peel::Options kTiledRuns[] = {
    run_options(0, 1, 1), run_options(0, 2, 3), run_options(0, 3, 24), run_options(7, 2, 8192), run_options(0, 4, 8192),
};

// Aborts unless the streaming path, with blocks of a few points, writes the global edges.
void check_streaming(const std::vector<Point>& points, const Reconstruction& global) {
    for (std::size_t block_points : {1, 5, 40}) {
        peel::StreamOptions options;
        options.block_points = block_points;
        options.tile_points = 3;
        options.threads = 2;
        std::vector<peel::Edge> edges;
        peel::reconstruct_streaming(
            [&](const std::function<void(std::span<const Point>)>& visit) {
                for (std::size_t at = 0; at < points.size(); at += 7)
                    visit(std::span<const Point>(points).subspan(at, std::min<std::size_t>(7, points.size() - at)));
            },
            options, [&](std::span<const peel::Edge> batch) { edges.insert(edges.end(), batch.begin(), batch.end()); });
        require(edges == global.edges);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Bytes in(data, size);
    const std::vector<Point> points = decode(in);
    const Reconstruction global = peel::reconstruct(points, run_options(1, 1, 8192));
    check_invariants(points, global);
    for (const peel::Options& options : kTiledRuns) check_same(global, peel::reconstruct(points, options));
    check_streaming(points, global);
    // The filters of the final graph (jumps, chains, outliers) agree between the paths too.
    peel::Options filtered = run_options(1, 1, 8192);
    filtered.jump_ratio = 3.0;
    filtered.drop_chains = true;
    const Reconstruction global_filtered = peel::reconstruct(points, filtered);
    check_invariants(points, global_filtered);
    filtered.path = peel::Options::Path::automatic;
    filtered.threads = 2;
    filtered.tile_points = 24;
    check_same(global_filtered, peel::reconstruct(points, filtered));
    return 0;
}
