// The tiled path: bin into cells, find the global hull, peel tiles in
// parallel, and join the two-shortest choices into the final edges.
#include <algorithm>
#include <atomic>
#include <cmath>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "engine/pipeline/stages.hpp"
#include "engine/prune/degree_constraint.hpp"
#include "engine/prune/edge_sort.hpp"
#include "engine/tile/grid.hpp"
#include "engine/triangulate/certified_tile.hpp"
#include "engine/triangulate/hull.hpp"

namespace peel::detail {
namespace {

// The target tile size implied by the options.
double tile_points_of(const Options& options, std::size_t point_count) {
    if (options.path == Options::Path::tiled && options.tile_count > 0)
        return std::max(1.0, double(point_count) / options.tile_count);
    return std::max<double>(1.0, double(options.tile_points));
}

// Sums tile counts across threads.
struct Totals {
    std::atomic<std::size_t> delaunay_edges{0}, step1_edges{0}, triangulated{0}, rounds{0}, flowers{0};
    void add(const TileCounts& c) {
        delaunay_edges += c.delaunay_edges;
        step1_edges += c.step1_edges;
        triangulated += c.triangulated;
        rounds += c.rounds;
        flowers += c.flowers;
    }
};

// Rewrites edges from bin positions to input ids, in place (unsorted).
void rename_edges(std::vector<Edge>& edges, std::span<const PointId> id) {
    tbb::parallel_for(std::size_t{0}, edges.size(),
                      [&](std::size_t i) { edges[i] = make_edge(id[edges[i].a], id[edges[i].b]); });
}

// Rewrites edges from bin positions to input ids, in place, and sorts them.
void edges_as_ids(std::vector<Edge>& edges, std::span<const PointId> id, std::size_t point_count) {
    rename_edges(edges, id);
    sort_edges_by_smaller(edges, 0, static_cast<PointId>(point_count));
}

// Rewrites curve vertices and isolated points from bin positions to input ids.
void curves_as_ids(Reconstruction& r, std::span<const PointId> id) {
    tbb::parallel_for(std::size_t{0}, r.curves.ids.size(), [&](std::size_t k) { r.curves.ids[k] = id[r.curves.ids[k]]; });
    for (PointId& p : r.isolated) p = id[p];
    tbb::parallel_sort(r.isolated.begin(), r.isolated.end());
}

// Assembles the curves (on bin positions); once their incidence lists are
// built, a second task renames the edges to ids in place, sorts them and hands
// them to plan.edges_ready, so that on two cores an edge format is written in
// the time of the curves. (A radix sort in place, not the counting sort: the
// curves stage holds the most memory. On one thread the curves come first and
// the counting sort after.)
void curves_beside_edges(const CellBins& bins, const PathPlan& plan, Reconstruction& r, StageClock& clock) {
    tbb::task_group edges_task;
    const auto rename_and_hand = [&] {
        edges_task.run([&] {
            rename_edges(r.edges, bins.id);
            sort_edges(r.edges);
            plan.edges_ready(r.edges);
        });
    };
    try {
        finish_curves(bins.xy, {}, plan, r, clock, rename_and_hand);
    } catch (...) {
        edges_task.wait();  // rethrows the task's exception first, if it had one
        throw;
    }
    edges_task.wait();
}

// Runs every tile in parallel and, when asked, joins their choices into edges between bin positions.
// The per-thread scratch and the choices are freed before the curves are built.
std::vector<Edge> peel_tiles(const CellBins& bins, const HullEdges& hull, const std::vector<TileRect>& tiles,
                             const Options& options, bool join, Totals& totals, StageClock& clock,
                             StarSummary& summary, SpacingHistogram& spacing) {
    ShortestTwo shortest(bins.xy.size());
    {
        tbb::enumerable_thread_specific<TileScratch> scratch(
            [&] { return TileScratch(bins.grid.cell_count(), bins.xy.size()); });
        std::atomic<std::size_t> done{0};
        tbb::parallel_for(std::size_t{0}, tiles.size(), [&](std::size_t t) {
            totals.add(peel_tile(bins, hull, tiles[t], scratch.local(), shortest, summary));
            const std::size_t finished = ++done;
            if (options.progress && tbb::this_task_arena::current_thread_index() == 0)
                options.progress(double(finished) / double(tiles.size()));
        });
        for (const TileScratch& s : scratch) spacing.merge(s.spacing);
    }
    clock.lap("tiles");
    return join ? mutual_edges(shortest) : std::vector<Edge>{};
}

// Rewrites star facts from bin positions to input ids (duplicates get none).
StarSummary summary_as_ids(const StarSummary& by_position, std::span<const PointId> id, std::size_t point_count) {
    StarSummary by_id;
    if (!by_position.flower.empty()) {
        by_id.flower.assign(point_count, 0);
        for (std::size_t k = 0; k < id.size(); ++k) by_id.flower[id[k]] = by_position.flower[k];
    }
    if (!by_position.nearest.empty()) {
        by_id.nearest.assign(point_count, ShortestTwo::kNone);
        by_id.second.assign(point_count, ShortestTwo::kNone);
        const auto rename = [&](PointId q) { return q == ShortestTwo::kNone ? q : id[q]; };
        for (std::size_t k = 0; k < id.size(); ++k) {
            by_id.nearest[id[k]] = rename(by_position.nearest[k]);
            by_id.second[id[k]] = rename(by_position.second[k]);
        }
    }
    return by_id;
}

}  // namespace

void run_tiled(std::span<const Point> points, const Options& options, const PathPlan& plan, Reconstruction& r,
               StageClock& clock, StarSummary& summary) {
    if (points.size() < 3) throw NotTileable("too few points");
    CellBins bins = bin_points(points, kPointsPerCell);
    clock.lap("bin");
    const HullEdges hull = global_hull(bins);
    clock.lap("hull");

    const std::vector<TileRect> tiles = make_tiles(bins.grid, tile_points_of(options, points.size()));
    Totals totals;
    StarSummary by_position;
    StarNeeds needs = plan.needs;
    needs.nearest |= plan.theta.on();
    by_position.prepare(needs, bins.xy.size());
    SpacingHistogram spacing;
    r.edges = peel_tiles(bins, hull, tiles, options, plan.curves, totals, clock, by_position, spacing);  // on bin positions; ids come back at the end
    std::vector<CellBox>().swap(bins.box);
    clock.lap("join");
    if (plan.curves) {
        restore_stage(bins.xy, plan, by_position, r, clock);
        if (plan.edges_ready && !plan.drop_chains && tbb::this_task_arena::max_concurrency() > 1) {
            curves_beside_edges(bins, plan, r, clock);
        } else {
            finish_curves(bins.xy, {}, plan, r, clock);
            edges_as_ids(r.edges, bins.id, points.size());
        }
        curves_as_ids(r, bins.id);
    }
    if (plan.needs.flowers || plan.needs.nearest) summary = summary_as_ids(by_position, bins.id, points.size());
    clock.lap("ids");

    r.duplicates = bins.duplicates;
    r.stats.input.points = points.size();
    r.stats.input.duplicates = r.duplicates.size();
    r.stats.input.vertices = bins.xy.size();
    r.stats.tiling.tiles = tiles.size();
    r.stats.edges.delaunay = totals.delaunay_edges;
    r.stats.edges.step1 = totals.step1_edges;
    r.stats.tiling.triangulated_points = totals.triangulated;
    r.stats.tiling.certification_rounds = totals.rounds;
    r.stats.noise.flower_vertices = totals.flowers;
    const FlowerCensus flowers = census(spacing);
    r.stats.noise.dense_vertices = flowers.dense;
    r.stats.noise.dense_flower_vertices = flowers.dense_flowers;
    r.stats.noise.dense_same_side_vertices = flowers.dense_same_side;
}

}  // namespace peel::detail
