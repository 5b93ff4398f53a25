// Peer: CGAL Alpha_shape_2 boundary edges (Edelsbrunner, Kirkpatrick, Seidel 1983).
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <sstream>

#include "peers.hpp"

namespace peel::peers {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Alpha_shape_vertex_base_2<K, CGAL::Triangulation_vertex_base_with_info_2<PointId, K>>;
using Fb = CGAL::Alpha_shape_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;
using AlphaShape = CGAL::Alpha_shape_2<Dt>;

// Candidate alphas tried by the sweep.
constexpr std::size_t kSweepSteps = 48;

// The boundary edges at the shape's current alpha and mode, as input ids.
std::vector<Edge> boundary_edges(const AlphaShape& as) {
    std::vector<Edge> edges;
    for (auto it = as.alpha_shape_edges_begin(); it != as.alpha_shape_edges_end(); ++it) {
        const auto& [face, i] = *it;
        edges.push_back(make_edge(face->vertex(as.cw(i))->info(), face->vertex(as.ccw(i))->info()));
    }
    std::sort(edges.begin(), edges.end());
    return edges;
}

// The parameters as JSON members.
std::string describe(double alpha, AlphaShape::Mode mode, bool swept) {
    std::ostringstream out;
    out << "\"alpha\": " << alpha << ", \"mode\": \"" << (mode == AlphaShape::GENERAL ? "general" : "regularized")
        << "\", \"alpha_from\": \"" << (swept ? "sweep against truth" : "find_optimal_alpha(1)") << "\"";
    return out.str();
}

// The best alpha and mode against the truth over spectrum quantiles (log-spaced in rank).
PeerOutput sweep(AlphaShape& as, const PeerInput& in) {
    PeerOutput best;
    double best_f1 = -1.0, best_rms = 0.0;
    const std::size_t n = as.number_of_alphas();
    for (AlphaShape::Mode mode : {AlphaShape::REGULARIZED, AlphaShape::GENERAL}) {
        as.set_mode(mode);
        std::size_t last = n;
        for (std::size_t k = 0; k < kSweepSteps; ++k) {
            const double frac = static_cast<double>(k) / static_cast<double>(kSweepSteps - 1);
            const auto rank = static_cast<std::size_t>(std::pow(static_cast<double>(n), frac)) - 1;
            if (rank == last || rank >= n) continue;
            last = rank;
            as.set_alpha(as.get_nth_alpha(rank));
            std::vector<Edge> edges = boundary_edges(as);
            const double f1 = score_against_truth(in, edges, false).f1;
            if (f1 < best_f1) continue;  // distances only for contenders: they cost more
            const double rms = score_against_truth(in, edges, true).rms;
            if (f1 == best_f1 && !(rms < best_rms)) continue;
            best_f1 = f1;
            best_rms = rms;
            best = {std::move(edges), describe(as.get_alpha(), mode, true)};
        }
    }
    return best;
}

}  // namespace

PeerOutput run_alpha(const PeerInput& in) {
    std::vector<std::pair<K::Point_2, PointId>> pts;
    for (PointId i = 0; i < in.points.size(); ++i) pts.emplace_back(K::Point_2(in.points[i].x, in.points[i].y), i);
    Dt dt(pts.begin(), pts.end());
    AlphaShape as(dt, 0, AlphaShape::REGULARIZED);
    if (as.number_of_alphas() == 0) return {{}, describe(0, AlphaShape::REGULARIZED, false)};
    if (in.truth) return sweep(as, in);
    as.set_alpha(*as.find_optimal_alpha(1));
    return {boundary_edges(as), describe(as.get_alpha(), AlphaShape::REGULARIZED, false)};
}

}  // namespace peel::peers
