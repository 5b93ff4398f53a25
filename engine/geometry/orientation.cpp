// Exact orientation through CGAL's filtered predicates.
#include "engine/geometry/orientation.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace peel::detail {

int orientation_exact(const Point& a, const Point& b, const Point& c) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    static const K::Orientation_2 orient = K().orientation_2_object();
    return static_cast<int>(orient(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y), K::Point_2(c.x, c.y)));
}

}  // namespace peel::detail
