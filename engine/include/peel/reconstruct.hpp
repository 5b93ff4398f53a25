// The peel pipeline: points in, edges and curves out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "peel/curves.hpp"
#include "peel/errors.hpp"
#include "peel/types.hpp"

namespace peel {

// A stage parameter (μ or ϑ): off, a value, a multiple of the median
// nearest-neighbour spacing (μ only), or chosen from the data.
struct StageParameter {
    enum class Mode : std::uint8_t { off, value, spacing_multiple, automatic };
    Mode mode = Mode::off;
    double value = 0.0;  // the distance (μ) or ratio (ϑ), or the spacing multiple

    bool on() const { return mode != Mode::off; }
};

// The chain filter (Options::drop_chains) drops the curves of fewer vertices
// than kChainMinVertices or a mean absolute turning angle above
// kChainMaxMeanTurn radians (engine/curves/chains.hpp applies them).
constexpr std::size_t kChainMinVertices = 8;
constexpr double kChainMaxMeanTurn = 0.5;
// Outlier chains are detected (Options::drop_chains_when_outliers) where the
// curves the filter would drop have a median edge this many times the kept curves'.
constexpr double kChainOutlierEdgeRatio = 3.0;

// How to run a reconstruction.
struct Options {
    // Which triangulation the run takes; every path gives the same bytes (docs/design.md).
    enum class Path : std::uint8_t {
        automatic,  // tiles of about tile_points points; the global triangulation where the input cannot be tiled
        global,     // the single global triangulation (the exact oracle)
        tiled,      // about tile_count tiles (0: of about tile_points points); global where it cannot be tiled
    };
    Path path = Path::automatic;
    unsigned tile_count = 0;      // Path::tiled: about this many tiles
    unsigned threads = 0;         // 0: all cores
    std::size_t tile_points = 8192;  // target points per tile of the tiled path
    StageParameter mu;            // noise simplification with the μ-disc (docs/design.md §7)
    bool keep_uncovered = false;  // μ: keep the vertices within μ of no centre beside the centres (the
                                  // paper's text); by default the simplified set is the centres alone
    bool net = false;             // μ: complete the centres to a μ-net of the vertices: those within μ of no
                                  // centre are candidates too, after the flowers (beyond the paper; --mu auto
                                  // always does, unless keep_uncovered)
    bool refine = true;           // μ: also give the curves moved onto the middle of the noisy band
                                  // (Reconstruction::refined; beyond the paper)
    StageParameter theta;         // self-intersection restoration with ϑ (docs/design.md §6)
    bool drop_chains = false;     // drop short or zig-zag curves (outlier chains; beyond the paper), take
                                  // the vertices left isolated out as outliers and reconstruct the rest again
    bool drop_chains_when_outliers = false;  // with drop_chains: only where the first pass shows
                                             // outlier chains (Stats::outliers.chains; --auto)
    double jump_ratio = 0.0;      // > 0 (at least 1): drop every edge more than this many times longer than
                                  // every other edge at both its ends (a jump across a gap; beyond the paper)
    std::function<void(double)> progress;  // if set: the fraction of tiles done, from the calling thread
    // If set: called once with the final edges (sorted, input ids) as soon as
    // they are known. On the tiled path without the chain filter that is
    // before the curves are assembled, on another thread while they are
    // (an edge format can be written meanwhile); otherwise at the end.
    // What it throws comes out of reconstruct().
    std::function<void(std::span<const Edge>)> edges_ready;
};

// Sets the path the CLI's `--tiles N` names: 0 automatic, 1 the global path,
// N > 1 about N tiles.
inline void set_tiles(Options& options, unsigned tiles) {
    options.path = tiles == 0 ? Options::Path::automatic : tiles == 1 ? Options::Path::global : Options::Path::tiled;
    options.tile_count = tiles > 1 ? tiles : 0;
}

// Wall time of one pipeline stage.
struct StageTime {
    std::string name;
    double seconds = 0.0;
};

// The input: points read and how many are distinct.
struct InputStats {
    std::size_t points = 0;      // input points
    std::size_t duplicates = 0;  // points that repeat an earlier point's coordinates
    std::size_t vertices = 0;    // distinct points
    bool operator==(const InputStats&) const = default;
};

// The edges of Steps 1-2.
struct EdgeStats {
    std::size_t delaunay = 0;  // finite Delaunay edges
    std::size_t step1 = 0;     // edges left after Step 1 (the graph G)
    std::size_t output = 0;    // final edges (after Step 2 and every later stage)
    bool operator==(const EdgeStats&) const = default;
};

// The work of the tiled path; it differs between paths that give the same bytes.
struct TilingStats {
    std::size_t tiles = 0;                 // tiles processed (0: the global path ran)
    std::size_t triangulated_points = 0;   // points in all local triangulations (halo overhead included)
    std::size_t certification_rounds = 0;  // tile rounds that inserted points to certify stars
    bool operator==(const TilingStats&) const = default;
};

// The final curves.
struct CurveStats {
    std::size_t closed = 0;
    std::size_t open = 0;
    std::size_t holes = 0;            // closed curves at odd depth
    std::size_t isolated_points = 0;  // vertices with no final edge
    bool operator==(const CurveStats&) const = default;
};

// The flower test on the input and the noise verdict it gives (noise_verdict).
struct NoiseStats {
    std::size_t flower_vertices = 0;           // input vertices with a valid flower (before any simplification)
    std::size_t dense_vertices = 0;            // vertices whose shortest edge is <= 1.5 x the median spacing
    std::size_t dense_flower_vertices = 0;     // of those, the flower vertices
    std::size_t dense_same_side_vertices = 0;  // of those, the ones whose two nearest neighbours lie < 90° apart
    bool detected = false;                     // the flower verdict (see noise_verdict)
    double median_spacing = 0.0;               // median nearest-neighbour distance (when μ needed it)
    bool operator==(const NoiseStats&) const = default;
};

// The μ stage (docs/design.md §7).
struct MuStats {
    double distance = 0.0;            // the μ distance used; 0: no simplification
    std::size_t centres = 0;          // selected flower centres
    std::size_t simplified_away = 0;  // vertices other than the centres (and, with keep_uncovered, the
                                      // vertices within μ of no centre), dropped before Steps 1-2
    std::size_t uncovered = 0;        // with keep_uncovered: the vertices within μ of no centre, kept
    std::size_t net_centres = 0;      // with the net: the centres that are not flower vertices
    std::size_t retained_flower_vertices = 0;  // flower vertices of the simplified set
    std::string choice;                        // --mu auto: the μ chosen and why, with every try's fragments
    std::size_t refined_vertices = 0;          // vertices of the refined curves (0: not refined)
    bool operator==(const MuStats&) const = default;
};

// The ϑ stage (docs/design.md §6) and the faces through its junctions.
struct CrossingStats {
    double theta = 0.0;           // the ϑ used; 0: no restoration
    std::size_t curve_ends = 0;   // vertices of degree 1 after Step 2 (when ϑ ran)
    std::size_t added_edges = 0;  // edges added by ϑ
    std::size_t junctions = 0;    // vertices of degree >= 3 (made by ϑ)
    std::size_t faces = 0;        // faces through junctions (Reconstruction::faces)
    std::size_t loose_ends = 0;   // vertices of degree 1 left after ϑ
    bool operator==(const CrossingStats&) const = default;
};

// What the edge filters of the last pass removed (beyond the paper).
struct FilterStats {
    std::size_t dropped_curves = 0;  // curves the spurious-chain filter removed
    std::size_t dropped_edges = 0;   // their edges
    std::size_t jump_edges = 0;      // edges the jump filter removed
    bool operator==(const FilterStats&) const = default;
};

// The outlier chains the first pass shows and the outliers --drop-chains takes out.
struct OutlierStats {
    double edge_ratio = 0.0;    // the chain filter on the first pass: the median edge of the curves it
                                // would drop over that of the curves it keeps (0: either is empty)
    bool chains = false;        // that ratio is at least kChainOutlierEdgeRatio: outlier chains
    std::size_t taken_out = 0;  // vertices taken out as outliers (--drop-chains)
    std::size_t rounds = 0;     // reconstructions after the first, each without the outliers found so far
    bool operator==(const OutlierStats&) const = default;
};

// Counts that describe one run, by stage; they feed the report and the
// summary. Each group compares with ==; the stage times stay apart.
struct Stats {
    InputStats input;
    EdgeStats edges;
    TilingStats tiling;
    CurveStats curves;
    NoiseStats noise;
    MuStats mu;
    CrossingStats crossings;
    FilterStats filtered;
    OutlierStats outliers;
    std::vector<StageTime> stages;  // wall time per stage, in run order
};

// The curves of a μ run moved onto the middle of the noisy band: each coarse
// edge resampled into several vertices, each moved along the curve's normal to
// the mean of the input points within μ (beyond the paper; docs/design.md §7).
struct RefinedCurves {
    std::vector<Point> points;  // the refined vertices, curve after curve
    Curves curves;              // the curves of the reconstruction, same kinds, depths and parents; ids into points
    bool empty() const { return curves.info.empty(); }
};

// Everything a reconstruction produces.
struct Reconstruction {
    std::vector<Edge> edges;          // final edges, a < b, sorted
    Curves curves;
    std::vector<PointId> isolated;    // vertices with no final edge, ascending
    std::vector<PointId> duplicates;  // ids whose coordinates repeat a smaller id, ascending
    std::vector<PointId> centres;     // μ: the selected flower centres, ascending
    std::vector<PointId> removed;     // μ: vertices simplified away, ascending
    std::vector<PointId> outliers;    // --drop-chains: vertices left out of the final Steps 1-2, ascending;
                                      // they have no edge and are among the isolated points
    RefinedCurves refined;            // μ with Options::refine: the curves on the band's middle; else empty
    std::vector<PointId> junctions;   // ϑ: vertices of degree 3 or more, ascending
    std::vector<Face> faces;          // ϑ: the faces whose outer ring runs through a junction (figure-eight lobes)
    Stats stats;
};

// What the μ stage alone finds (simplify()): the centres and what they
// replace; the retained points are the ids in none of the three lists.
struct Simplification {
    std::vector<PointId> centres;     // the selected flower centres, ascending
    std::vector<PointId> removed;     // vertices simplified away, ascending (with keep_uncovered, not the
                                      // vertices within μ of no centre: those are retained beside the centres)
    std::vector<PointId> duplicates;  // ids whose coordinates repeat a smaller id, ascending
    double mu = 0.0;                  // the μ distance used
    std::string mu_choice;            // --mu auto: the μ chosen and why, with every try's fragments; else empty
    Stats stats;                      // the input and noise counts (points, flowers, the noise verdict, centres,
                                      // simplified_away, uncovered; with --mu auto also those of the chosen try)
};

// Runs the pipeline of docs/design.md (Semantics) on the points: μ simplification when
// options.mu is on, Steps 1-2, ϑ restoration when options.theta is on, curves.
// Throws TooManyPoints beyond kMaxPoints points and InvalidOption for an
// option value it cannot take (peel/errors.hpp).
Reconstruction reconstruct(std::span<const Point> points, const Options& options = {});

// Runs work with at most `threads` worker threads (0: all cores) for the
// engine's and the readers' parallel loops inside it: concurrent jobs that
// each take their share of the cores do not oversubscribe them.
void with_threads(unsigned threads, const std::function<void()>& work);

// The μ stage alone: the flower test, the centres and the retained set.
// Throws as reconstruct() does, and InvalidOption when options.mu is off.
Simplification simplify(std::span<const Point> points, const Options& options);

// The noise verdict, on the dense vertices (shortest edge at most 1.5 times
// the median spacing, from a histogram in 1/16-octave bins; sparse outliers
// are not dense): noise is detected when there are at least 200 of them, at
// least 2.5 % have a valid flower, and at least 10 % see their two nearest
// neighbours less than 90 degrees apart (a band, not a line: on a clean curve
// that happens only at ends, sharp corners and near contacts; a filled
// lattice block is all flowers but its nearest two are at 90 or 180 degrees).
bool noise_verdict(const Stats& stats);

}  // namespace peel
