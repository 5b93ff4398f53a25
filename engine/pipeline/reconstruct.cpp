// The global pipeline: triangulate + Step 1, deduplicate, Step 2, curves, nesting.
#include "peel/reconstruct.hpp"

#include <chrono>
#include <numeric>
#include <stdexcept>

#include "engine/curves/assemble.hpp"
#include "peel/delaunay.hpp"
#include "engine/peel/degree_constraint.hpp"
#include "engine/points/dedup.hpp"
#include "engine/triangulate/global_dt.hpp"

namespace peel {
namespace {

// Measures the wall time of consecutive stages into Stats::stages.
class StageClock {
public:
    explicit StageClock(Stats& stats) : stats_(stats), start_(now()) {}
    // Ends the running stage under the given name and starts the next one.
    void lap(const char* name) {
        const auto t = now();
        stats_.stages.push_back({name, std::chrono::duration<double>(t - start_).count()});
        start_ = t;
    }

private:
    static std::chrono::steady_clock::time_point now() { return std::chrono::steady_clock::now(); }
    Stats& stats_;
    std::chrono::steady_clock::time_point start_;
};

// Fills the curve counts of the stats from the assembled curves.
void count_curves(const Reconstruction& r, Stats& stats) {
    for (const CurveInfo& info : r.curves.info) {
        if (info.kind == CurveKind::open) ++stats.open_curves;
        else ++stats.closed_curves, stats.holes += info.depth % 2;
    }
    stats.isolated_points = r.isolated.size();
    stats.output_edges = r.edges.size();
}

}  // namespace

Reconstruction reconstruct(std::span<const Point> points, const Options& options) {
    if (options.tiles != 1) throw std::invalid_argument("only the global path (tiles = 1) is available");
    if (points.size() >= std::size_t{0xffffffffu}) throw std::invalid_argument("too many points for 32-bit ids");
    Reconstruction r;
    r.stats.points = points.size();
    StageClock clock(r.stats);

    // Duplicates are rare: triangulate all ids and deduplicate only when CGAL merged some.
    std::vector<PointId> vertices(points.size());
    std::iota(vertices.begin(), vertices.end(), PointId{0});
    PeeledTriangulation peeled = triangulate_and_peel(points, vertices);
    r.stats.delaunay_edges = peeled.delaunay_edges;
    r.stats.step1_edges = peeled.graph.size();
    clock.lap("triangulate+step1");

    if (peeled.vertex_count != points.size()) {
        UniquePoints unique = deduplicate(points);
        for (Edge& e : peeled.graph) e = make_edge(unique.representative[e.a], unique.representative[e.b]);
        vertices = std::move(unique.vertices);
        r.duplicates = std::move(unique.duplicates);
    }
    r.stats.duplicates = r.duplicates.size();
    r.stats.vertices = vertices.size();
    clock.lap("deduplicate");

    r.edges = apply_degree_constraint(points, peeled.graph);
    peeled.graph = {};
    clock.lap("step2");

    Assembled assembled = assemble_curves(points, vertices, r.edges);
    r.curves = std::move(assembled.curves);
    r.isolated = std::move(assembled.isolated);
    nest_closed_curves(r.curves, points);
    clock.lap("curves");

    count_curves(r, r.stats);
    return r;
}

std::vector<Edge> delaunay_edges(std::span<const Point> points) {
    return triangulate_edges(points, deduplicate(points).vertices);
}

}  // namespace peel
