// Peer reconstruction methods for the quality benchmark (CGAL), one translation
// unit each; peers.cpp holds the command line and the shared helpers.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "peel/evaluate/metrics.hpp"
#include "peel/types.hpp"

namespace peel::peers {

// What a peer reads: the points and, optionally, the truth to tune against.
struct PeerInput {
    std::vector<Point> points;
    std::optional<std::vector<Edge>> truth;  // normalised (evaluate::normalized_edges)
};

// What a peer writes: edges between input ids and the parameter it used.
struct PeerOutput {
    std::vector<Edge> edges;
    std::string parameters;  // JSON members, e.g. "\"alpha\": 2.5, \"mode\": \"general\""
};

// Maps segments with free end points to edges between the nearest input points
// (segments whose ends snap to the same point are dropped); sorted, unique.
std::vector<Edge> snap_segments(const std::vector<Point>& points, const std::vector<std::pair<Point, Point>>& segments);

// Edge F1 and two-sided RMS distance of edges against the input's truth (which must be present).
struct TruthScore {
    double f1 = 0.0;
    double rms = 0.0;
};
TruthScore score_against_truth(const PeerInput& in, const std::vector<Edge>& edges, bool with_distance);

// Optimal-transport reconstruction (de Goes et al.): decimate to each fraction
// `keep` of the input vertices; with a truth, the fraction with the smallest
// two-sided RMS distance wins, else the first fraction is used.
PeerOutput run_otr(const PeerInput& in, const std::vector<double>& keep);

// Alpha shape boundary edges. With a truth: the best of a sweep over alpha
// quantiles in both modes (highest edge F1, then smallest RMS); without one:
// REGULARIZED at CGAL's find_optimal_alpha(1).
PeerOutput run_alpha(const PeerInput& in);

}  // namespace peel::peers
