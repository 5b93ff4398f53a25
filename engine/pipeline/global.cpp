// The global path: one triangulation of all points, Step 1 on its faces, Step 2.
#include <numeric>

#include "engine/pipeline/stages.hpp"
#include "engine/points/dedup.hpp"
#include "engine/prune/degree_constraint.hpp"
#include "engine/triangulate/global_dt.hpp"

namespace peel::detail {

namespace {

// Moves the star facts of vertices that CGAL named by a duplicate id onto the
// representative (the smallest id), and renames their neighbours likewise.
void summary_to_representatives(StarSummary& summary, std::span<const PointId> representative,
                                std::span<const PointId> duplicates) {
    const auto rename = [&](std::vector<PointId>& ids) {
        for (PointId& q : ids)
            if (q != ShortestTwo::kNone) q = representative[q];
    };
    rename(summary.nearest);
    rename(summary.second);
    for (PointId d : duplicates) {
        const PointId r = representative[d];
        if (!summary.flower.empty() && summary.flower[d]) {
            summary.flower[r] = 1;
            summary.flower[d] = 0;
        }
        if (!summary.nearest.empty() && summary.nearest[d] != ShortestTwo::kNone) {
            summary.nearest[r] = summary.nearest[d];
            summary.second[r] = summary.second[d];
            summary.nearest[d] = summary.second[d] = ShortestTwo::kNone;
        }
    }
}

}  // namespace

void run_global(std::span<const Point> points, const PathPlan& plan, Reconstruction& r, StageClock& clock,
                StarSummary& summary) {
    // Duplicates are rare: triangulate all ids and deduplicate only when CGAL merged some.
    std::vector<PointId> all(points.size());
    std::iota(all.begin(), all.end(), PointId{0});
    StarNeeds needs = plan.needs;
    needs.nearest |= plan.theta.on();
    summary.prepare(needs, points.size());
    PeeledTriangulation peeled = triangulate_and_peel(points, all, summary);
    r.stats.edges.delaunay = peeled.delaunay_edges;
    r.stats.edges.step1 = peeled.graph.size();
    r.stats.tiling.triangulated_points = peeled.vertex_count;
    r.stats.noise.flower_vertices = peeled.flower_vertices;
    const FlowerCensus flowers = census(peeled.spacing);
    r.stats.noise.dense_vertices = flowers.dense;
    r.stats.noise.dense_flower_vertices = flowers.dense_flowers;
    r.stats.noise.dense_same_side_vertices = flowers.dense_same_side;
    clock.lap("triangulate+step1");

    if (peeled.vertex_count != points.size()) {
        UniquePoints unique = deduplicate(points);
        for (Edge& e : peeled.graph) e = make_edge(unique.representative[e.a], unique.representative[e.b]);
        summary_to_representatives(summary, unique.representative, unique.duplicates);
        r.duplicates = std::move(unique.duplicates);
    }
    r.stats.input.duplicates = r.duplicates.size();
    r.stats.input.vertices = points.size() - r.duplicates.size();
    clock.lap("deduplicate");
    if (!plan.curves) return;

    r.edges = apply_degree_constraint(points, peeled.graph);
    clock.lap("step2");
    restore_stage(points, plan, summary, r, clock);
    finish_curves(points, r.duplicates, plan, r, clock);
}

}  // namespace peel::detail
