// The peel pipeline: points in, edges and curves out.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "peel/curves.hpp"
#include "peel/types.hpp"

namespace peel {

// How to run a reconstruction.
struct Options {
    unsigned tiles = 0;           // 1: the single global triangulation (the oracle); 0: tiles of
                                  // about tile_points points; N > 1: about N tiles
    unsigned threads = 0;         // 0: all cores
    std::size_t tile_points = 8192;  // target points per tile of the tiled path
};

// Wall time of one pipeline stage.
struct StageTime {
    std::string name;
    double seconds = 0.0;
};

// Counts that describe one run; they feed the report and the summary.
struct Stats {
    std::size_t points = 0;          // input points
    std::size_t duplicates = 0;      // points that repeat an earlier point's coordinates
    std::size_t vertices = 0;        // distinct points
    std::size_t delaunay_edges = 0;  // finite Delaunay edges
    std::size_t step1_edges = 0;     // edges left after Step 1 (the graph G)
    std::size_t output_edges = 0;    // edges after Step 2
    std::size_t closed_curves = 0;
    std::size_t open_curves = 0;
    std::size_t holes = 0;           // closed curves at odd depth
    std::size_t isolated_points = 0;
    std::size_t tiles = 0;                // tiles processed (0: the global path ran)
    std::size_t triangulated_points = 0;  // points in all local triangulations (halo overhead included)
    std::size_t certification_rounds = 0;  // tile rounds that inserted points to certify stars
    std::vector<StageTime> stages;
};

// Everything a reconstruction produces.
struct Reconstruction {
    std::vector<Edge> edges;          // final edges, a < b, sorted
    Curves curves;
    std::vector<PointId> isolated;    // vertices with no final edge, ascending
    std::vector<PointId> duplicates;  // ids whose coordinates repeat a smaller id, ascending
    Stats stats;
};

// Runs Steps 1-2 and curve assembly on the points (DESIGN section 2).
Reconstruction reconstruct(std::span<const Point> points, const Options& options = {});

}  // namespace peel
