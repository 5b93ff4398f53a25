// Curves assembled from the final edge graph (DESIGN 2.8).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "peel/types.hpp"

namespace peel {

// What a curve is: a cycle or a path of the final graph.
enum class CurveKind : std::uint8_t { closed, open };

// Facts about one curve; its vertices live in Curves::ids.
struct CurveInfo {
    CurveKind kind = CurveKind::open;
    std::size_t first = 0;   // offset of the first vertex in Curves::ids
    std::size_t count = 0;   // vertex count (a closed curve does not repeat its first vertex)
    int depth = -1;          // closed curves: number of closed curves around it; open: -1
    int parent = -1;         // closed curves: index of the enclosing closed curve, or -1
};

// All curves of a reconstruction, flat: one id array, one info per curve.
// Closed curves run counter-clockwise at even depth (outer boundaries) and
// clockwise at odd depth (holes); each starts at its lex-smallest vertex.
// Open curves start at the lex-smaller of their two ends.
struct Curves {
    std::vector<PointId> ids;
    std::vector<CurveInfo> info;

    // The vertex ids of curve c, in order.
    std::span<const PointId> vertices(std::size_t c) const {
        return {ids.data() + info[c].first, info[c].count};
    }
    std::size_t size() const { return info.size(); }
};

// A polygon with holes: an outer closed curve and the holes directly inside it.
struct Polygon {
    std::size_t outer = 0;
    std::vector<std::size_t> holes;
};

// Groups nested closed curves into polygons (even depth outer, odd depth holes).
std::vector<Polygon> polygons_of(const Curves& curves);

// Twice the signed area of closed curve c (positive when counter-clockwise).
double signed_area2(const Curves& curves, std::size_t c, std::span<const Point> points);

// Euclidean length of curve c (closed curves include the closing edge).
double curve_length(const Curves& curves, std::size_t c, std::span<const Point> points);

}  // namespace peel
