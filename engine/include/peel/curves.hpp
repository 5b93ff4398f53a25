// Curves assembled from the final edge graph (docs/design.md §8).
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
    std::size_t component = 0;  // the connected piece of the edge graph: the smallest index of its curves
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

// A bounded face of the final edge graph whose outer ring runs through a
// junction (a vertex of degree 3 or more, made by ϑ): the lobes of a figure
// eight. Rings start at their lex-smallest vertex and do not repeat it.
struct Face {
    std::vector<PointId> shell;               // counter-clockwise
    std::vector<std::vector<PointId>> holes;  // clockwise: the pieces of the graph directly inside
    std::size_t component = 0;                // the component of the curves around it
};

// True when open curve c starts and ends at one vertex (a loop through a junction).
inline bool is_loop(const Curves& curves, std::size_t c) {
    const auto ids = curves.vertices(c);
    return curves.info[c].kind == CurveKind::open && ids.size() > 2 && ids.front() == ids.back();
}

// Groups nested closed curves into polygons (even depth outer, odd depth holes).
std::vector<Polygon> polygons_of(const Curves& curves);

// Twice the signed area of the ring through ids (positive when counter-clockwise).
double ring_area2(std::span<const PointId> ring, std::span<const Point> points);

// Euclidean length of the path through ids; closed: with the edge back to its first vertex.
double path_length(std::span<const PointId> ids, std::span<const Point> points, bool closed);

// Twice the signed area of closed curve c (positive when counter-clockwise).
double signed_area2(const Curves& curves, std::size_t c, std::span<const Point> points);

// Euclidean length of curve c (closed curves include the closing edge).
double curve_length(const Curves& curves, std::size_t c, std::span<const Point> points);

}  // namespace peel
