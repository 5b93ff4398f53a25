// Pieces shared by the global and the tiled pipeline.
#pragma once

#include <chrono>
#include <functional>
#include <span>
#include <vector>

#include "engine/triangulate/star_summary.hpp"
#include "peel/reconstruct.hpp"

namespace peel::detail {

// Measures the wall time of consecutive stages into a list of stage times.
class StageClock {
public:
    explicit StageClock(std::vector<StageTime>& stages) : stages_(stages), start_(now()) {}
    // Ends the running stage under the given name and starts the next one.
    void lap(const char* name) {
        const auto t = now();
        stages_.push_back({name, std::chrono::duration<double>(t - start_).count()});
        start_ = t;
    }

private:
    static std::chrono::steady_clock::time_point now() { return std::chrono::steady_clock::now(); }
    std::vector<StageTime>& stages_;
    std::chrono::steady_clock::time_point start_;
};

// Seconds since t0.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What a path computes besides Steps 1-2 (the flower count always).
struct PathPlan {
    StarNeeds needs;        // star facts to hand back, indexed by id
    StageParameter theta;   // ϑ: off, a value or automatic
    bool curves = true;     // false: stop after the stars (the μ stage's first pass)
    bool drop_chains = false;  // the spurious-chain filter (engine/curves/chains.hpp)
    bool drop_chains_when_outliers = false;  // the filter drops curves only where outlier_chains() says so
    double jump_ratio = 0.0;   // > 0: the jump filter (engine/curves/chains.hpp)
    // ϑ auto joins only ends on real pieces (ends_of_real_curves); off on μ centres, which
    // outliers no longer reach and whose pieces have few vertices between crossings.
    bool theta_real_pieces = true;
    std::function<void(std::span<const Edge>)> edges_ready;  // if set: the tiled path hands it the final edges early
};

// The global path: one Delaunay triangulation of all points (the oracle).
void run_global(std::span<const Point> points, const PathPlan& plan, Reconstruction& r, StageClock& clock,
                StarSummary& summary);

// The tiled path; throws NotTileable where only the global path applies.
void run_tiled(std::span<const Point> points, const Options& options, const PathPlan& plan, Reconstruction& r,
               StageClock& clock, StarSummary& summary);

// Runs the ϑ stage on r.edges (vertices indexed like points and summary), as plan says.
void restore_stage(std::span<const Point> points, const PathPlan& plan, const StarSummary& summary,
                   Reconstruction& r, StageClock& clock);

// Drops the jumps from r.edges and assembles the curves, drops spurious chains
// (as the plan asks), nests the curves and fills the counts; the ids in
// `skipped` (ascending) are not vertices. Without the chain filter, edges_read
// (if set) is called once r.edges is no longer read (see assemble_curves).
void finish_curves(std::span<const Point> points, std::span<const PointId> skipped, const PathPlan& plan,
                   Reconstruction& r, StageClock& clock, const std::function<void()>& edges_read = {});

}  // namespace peel::detail
