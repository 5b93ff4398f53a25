// Straightforward sequential Peel: CGAL DT, Step 1 by sets, Step 2 by the greedy pass.
#include "reference_peel.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>

namespace peel::testing {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<PointId, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using DT = CGAL::Delaunay_triangulation_2<K, Tds>;
using IdPair = std::pair<PointId, PointId>;

// The "longer" key of docs/design.md §2 written out as a tuple.
std::tuple<double, double, double, double, double> order_key(std::span<const Point> pts, IdPair e) {
    Point p = pts[e.first], q = pts[e.second];
    if (std::make_pair(q.x, q.y) < std::make_pair(p.x, p.y)) std::swap(p, q);
    const double dx = p.x - q.x, dy = p.y - q.y;
    return {dx * dx + dy * dy, p.x, p.y, q.x, q.y};
}

IdPair ordered(PointId a, PointId b) { return a < b ? IdPair{a, b} : IdPair{b, a}; }

}  // namespace

std::vector<Edge> reference_edges(std::span<const Point> points) {
    // Duplicates: the first occurrence (smallest id) of each coordinate pair.
    std::map<std::pair<double, double>, PointId> first_id;
    for (PointId i = 0; i < points.size(); ++i) first_id.emplace(std::make_pair(points[i].x, points[i].y), i);
    std::vector<std::pair<K::Point_2, PointId>> sorted;
    for (const auto& [xy, id] : first_id) sorted.emplace_back(K::Point_2(xy.first, xy.second), id);
    using Traits = CGAL::Spatial_sort_traits_adapter_2<K, CGAL::First_of_pair_property_map<std::pair<K::Point_2, PointId>>>;
    CGAL::hilbert_sort(sorted.begin(), sorted.end(), Traits());
    DT dt;
    DT::Face_handle hint;
    for (const auto& [p, id] : sorted) {
        const auto v = dt.insert(p, hint);
        v->info() = id;
        hint = v->face();
    }

    std::set<IdPair> delaunay, longest;
    for (auto e : dt.finite_edges())
        delaunay.insert(ordered(e.first->vertex(DT::cw(e.second))->info(), e.first->vertex(DT::ccw(e.second))->info()));
    for (auto f : dt.finite_face_handles()) {
        const IdPair sides[3] = {ordered(f->vertex(0)->info(), f->vertex(1)->info()),
                                 ordered(f->vertex(1)->info(), f->vertex(2)->info()),
                                 ordered(f->vertex(2)->info(), f->vertex(0)->info())};
        longest.insert(*std::max_element(std::begin(sides), std::end(sides), [&](IdPair l, IdPair r) {
            return order_key(points, l) < order_key(points, r);
        }));
    }
    std::vector<IdPair> graph;
    std::set_difference(delaunay.begin(), delaunay.end(), longest.begin(), longest.end(), std::back_inserter(graph));

    // Step 2 as in the paper: longest edge first, drop it while an endpoint has degree > 2.
    std::sort(graph.begin(), graph.end(),
              [&](IdPair l, IdPair r) { return order_key(points, l) > order_key(points, r); });
    std::map<PointId, int> degree;
    for (auto [a, b] : graph) {
        ++degree[a];
        ++degree[b];
    }
    std::vector<Edge> kept;
    for (auto [a, b] : graph) {
        if (degree[a] > 2 || degree[b] > 2) {
            --degree[a];
            --degree[b];
        } else {
            kept.push_back(Edge{a, b});
        }
    }
    std::sort(kept.begin(), kept.end());
    return kept;
}

}  // namespace peel::testing
