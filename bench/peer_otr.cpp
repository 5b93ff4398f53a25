// Peer: CGAL Optimal_transportation_reconstruction_2 (de Goes, Cohen-Steiner, Alliez, Desbrun 2011).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Optimal_transportation_reconstruction_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>

#include "peers.hpp"

namespace peel::peers {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Otr = CGAL::Optimal_transportation_reconstruction_2<K>;

// The current output segments of the reconstruction, snapped to input ids.
std::vector<Edge> current_edges(const Otr& otr, const std::vector<Point>& points) {
    std::vector<K::Point_2> isolated;
    std::vector<K::Segment_2> segments;
    otr.list_output(std::back_inserter(isolated), std::back_inserter(segments));
    std::vector<std::pair<Point, Point>> free;
    for (const auto& s : segments)
        free.push_back({{s.source().x(), s.source().y()}, {s.target().x(), s.target().y()}});
    return snap_segments(points, free);
}

}  // namespace

PeerOutput run_otr(const PeerInput& in, const std::vector<double>& keep) {
    std::vector<K::Point_2> pts;
    for (const Point& p : in.points) pts.emplace_back(p.x, p.y);
    // Multiple-choice collapse selection (CGAL's suggested sample of 15): the exhaustive queue is ~10x slower.
    // Its samples come from a clock-seeded CGAL::Random inside the triangulation, so runs differ slightly.
    Otr otr(pts, boost::typed_identity_property_map<K::Point_2>(), boost::static_property_map<K::FT>(1), 15);
    std::vector<double> order = in.truth ? keep : std::vector<double>{keep.front()};
    std::sort(order.begin(), order.end(), std::greater<>());  // decimation only goes down
    PeerOutput best;
    double best_rms = std::numeric_limits<double>::infinity();
    std::size_t vertices = pts.size();
    for (double f : order) {
        const auto target = std::max<std::size_t>(2, static_cast<std::size_t>(std::llround(f * static_cast<double>(pts.size()))));
        if (target < vertices) {
            otr.run(static_cast<unsigned>(vertices - target));
            vertices = target;
        }
        std::vector<Edge> edges = current_edges(otr, in.points);
        const double rms = in.truth ? score_against_truth(in, edges, true).rms : 0.0;
        if (!best.parameters.empty() && !(rms < best_rms)) continue;
        best_rms = rms;
        std::ostringstream params;
        params << "\"keep\": " << f << ", \"vertices\": " << target;
        best = {std::move(edges), params.str()};
    }
    return best;
}

}  // namespace peel::peers
