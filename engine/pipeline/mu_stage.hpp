// The μ stage: the input's stars, the flower centres at a μ, and `--mu auto`'s
// tries (docs/design.md §7).
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "engine/triangulate/star_summary.hpp"
#include "peel/reconstruct.hpp"

namespace peel::detail {

// The first pass of the μ stage: the input's stars, without Steps 1-2.
struct Stars {
    Reconstruction base;   // duplicates, vertex and flower counts, stage times
    StarSummary summary;   // by id
    std::vector<PointId> vertices;
    // The flower vertices in greedy order (in_priority_order), then, for the
    // net, every other vertex in greedy order: the net's pass is the whole list.
    std::vector<PointId> by_priority;
    std::size_t flowers = 0;  // the flower vertices at the front of by_priority

    // The flower vertices in greedy order: the centres' candidates.
    std::span<const PointId> flowers_by_priority() const { return std::span(by_priority).first(flowers); }
};

// The selected centres and the vertices they cover, for one μ.
struct Selection {
    double mu = 0.0;
    std::vector<PointId> centres;   // ascending
    std::vector<PointId> removed;   // ascending
    std::vector<PointId> retained;  // ascending: the centres (and the uncovered vertices when kept)
    std::size_t uncovered = 0;      // uncovered vertices kept
    std::size_t net_centres = 0;    // centres the net added (not flower vertices)
};

// What a selection keeps: the flower centres alone (docs/design.md §7), with
// the vertices within μ of no centre (the paper's text), or the centres
// completed to a μ-net of every vertex (beyond the paper).
enum class Retain { centres, uncovered, net };

// The retained set the options ask for: uncovered with keep_uncovered, else
// the net under `--mu auto` or with Options::net, else the centres.
Retain retain_of(const Options& options);

// Runs the greedy selection and splits the vertices (docs/design.md §7) into
// the retained set `retain` names and the vertices simplified away.
Selection select(std::span<const Point> points, const Stars& stars, double mu, Retain retain);

// Copies the facts of the μ stage into a result.
void record_selection(const Stars& stars, const Selection& s, Reconstruction& r);

// The μ distance a value or spacing multiple asks for.
double mu_distance(const StageParameter& mu, double spacing);

// Selects and reconstructs at the μ asked for, or as `--mu auto` chooses.
std::pair<Selection, Reconstruction> simplify_and_reconstruct(std::span<const Point> points, const Options& options,
                                                              const Stars& stars);

// Reads the input's stars, its spacing when μ needs it, and the flowers' greedy order.
Stars stars_with_spacing(std::span<const Point> points, const Options& options);

}  // namespace peel::detail
