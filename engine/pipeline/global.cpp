// The global path: one triangulation of all points, Step 1 on its faces, Step 2.
#include <numeric>

#include "engine/peel/degree_constraint.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/points/dedup.hpp"
#include "engine/triangulate/global_dt.hpp"

namespace peel {

void run_global(std::span<const Point> points, Reconstruction& r, StageClock& clock) {
    // Duplicates are rare: triangulate all ids and deduplicate only when CGAL merged some.
    std::vector<PointId> all(points.size());
    std::iota(all.begin(), all.end(), PointId{0});
    PeeledTriangulation peeled = triangulate_and_peel(points, all);
    r.stats.delaunay_edges = peeled.delaunay_edges;
    r.stats.step1_edges = peeled.graph.size();
    r.stats.triangulated_points = peeled.vertex_count;
    clock.lap("triangulate+step1");

    if (peeled.vertex_count != points.size()) {
        UniquePoints unique = deduplicate(points);
        for (Edge& e : peeled.graph) e = make_edge(unique.representative[e.a], unique.representative[e.b]);
        r.duplicates = std::move(unique.duplicates);
    }
    r.stats.duplicates = r.duplicates.size();
    r.stats.vertices = points.size() - r.duplicates.size();
    clock.lap("deduplicate");

    r.edges = apply_degree_constraint(points, peeled.graph);
    clock.lap("step2");
    finish_curves(points, r.duplicates, r, clock);
}

}  // namespace peel
