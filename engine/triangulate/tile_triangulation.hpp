// A tile's Delaunay triangulation in flat arrays: incremental insertion with
// Lawson flips under CGAL's exact predicates and symbolic perturbation, so that
// it is the triangulation CGAL's Delaunay_triangulation_2 builds from the same
// points (unique under that perturbation), at a fraction of the cost.
//
// Vertex 0 is the infinite vertex; every hull edge has a ghost face (x, y, 0)
// whose finite edge x -> y has the outside on its left. Faces are
// counterclockwise; neighbor(f, i) is across the edge opposite vertex(f, i).
// Insert only distinct points. Faces are never deleted: a split reuses the
// face it splits, and a flip the two faces it flips.
#pragma once

#include <cstdint>
#include <vector>

#include "peel/types.hpp"

namespace peel::detail {

class TileTriangulation {
public:
    using VertexIndex = std::uint32_t;
    using FaceIndex = std::uint32_t;
    static constexpr VertexIndex kInfinite = 0;
    static constexpr FaceIndex kNoFace = ~FaceIndex{0};

    // Per-face flags for the tile's certification; reset whenever a face changes.
    struct FaceFlags {
        std::uint32_t violator = ~0u;  // a point last found in the circumdisk (a hint)
        std::uint8_t bits = 0;
    };

    // Empties the triangulation, keeping its memory.
    void clear();
    // Promises (or withdraws the promise) that every coordinate of the points
    // inserted and tested from now on is in_filter_range (engine/geometry):
    // the in-circle filter then skips its per-call check of its premise.
    void assume_safe_range(bool safe) { safe_range_ = safe; }
    // Inserts p (distinct from every vertex) with its info, walking from the
    // last insertion (insert nearby points one after another); returns its vertex.
    VertexIndex insert(const Point& p, PointId info);

    // 2 once three vertices are not collinear, else 1 (or 0 for fewer than two vertices).
    int dimension() const { return faces() ? 2 : vertices() > 1 ? 1 : 0; }
    // Finite vertices; they are 1 .. vertices().
    std::size_t vertices() const { return info_.size() - 1; }
    // Faces, ghost faces included; they are 0 .. faces() - 1.
    std::size_t faces() const { return face_data_.size(); }

    const Point& point(VertexIndex v) const { return point_[v]; }
    PointId info(VertexIndex v) const { return info_[v]; }
    // A face incident to v (dimension 2).
    FaceIndex face_of(VertexIndex v) const { return face_[v]; }
    // Starts loading v's first incident face into the cache (its star is visited soon).
    void prefetch_star(VertexIndex v) const { __builtin_prefetch(&face_data_[face_[v]]); }
    VertexIndex vertex(FaceIndex f, int i) const { return face_data_[f].vertex[i]; }
    FaceIndex neighbor(FaceIndex f, int i) const { return face_data_[f].across[i] >> 2; }
    // Index (0..2) of vertex v in face f, which holds it.
    int index(FaceIndex f, VertexIndex v) const { return vertex(f, 0) == v ? 0 : vertex(f, 1) == v ? 1 : 2; }
    bool is_infinite(FaceIndex f) const {
        return vertex(f, 0) == kInfinite || vertex(f, 1) == kInfinite || vertex(f, 2) == kInfinite;
    }
    FaceFlags& flags(FaceIndex f) { return face_data_[f].flags; }
    const FaceFlags& flags(FaceIndex f) const { return face_data_[f].flags; }

    // Calls visit(f) for the faces around finite vertex v, counterclockwise.
    template <class Visit>
    void for_each_incident_face(VertexIndex v, Visit visit) const {
        const FaceIndex first = face_of(v);
        FaceIndex f = first;
        do {
            visit(f);
            f = neighbor(f, ccw(index(f, v)));  // across the edge from v to vertex cw(i): the next face counterclockwise
        } while (f != first);
    }

    // True when s lies inside the circumcircle of finite face f, under CGAL's symbolic perturbation.
    bool inside_circumcircle(FaceIndex f, const Point& s) const;
    // Checks that neighbours agree, faces are counterclockwise and every edge is
    // locally Delaunay; throws std::logic_error otherwise (tests).
    void verify() const;

    static int ccw(int i) { return i == 2 ? 0 : i + 1; }
    static int cw(int i) { return i == 0 ? 2 : i - 1; }

private:
    // A neighbour reference: face * 4 + the index, in that face, of the vertex opposite the shared edge.
    using Across = std::uint32_t;
    struct FaceData {
        VertexIndex vertex[3];
        Across across[3];  // across[i]: the neighbour across the edge opposite vertex[i]
        FaceFlags flags;
    };
    enum class Where { kFace, kEdge, kOutside };
    struct Location {
        FaceIndex face;
        Where where;
        int edge;  // kEdge: the index opposite the edge p lies on
    };

    VertexIndex add_vertex(const Point& p, PointId info);
    void insert_vertex(VertexIndex v);
    void start_two_dimensions(VertexIndex c);
    FaceIndex new_face();
    void set_face(FaceIndex f, VertexIndex a, VertexIndex b, VertexIndex c);
    Across across(FaceIndex f, int i) const { return face_data_[f].across[i]; }
    void link(FaceIndex f, int i, Across g);
    void link(FaceIndex f, int i, FaceIndex g, int j) { link(f, i, g * 4 + Across(j)); }
    Location locate(const Point& p, FaceIndex hint) const;
    Location walk(const Point& p, FaceIndex f, int i) const;
    static Location location_in_face(FaceIndex f, const int side[3]);
    void insert_in_face(VertexIndex p, FaceIndex f);
    void insert_in_edge(VertexIndex p, FaceIndex f, int i);
    void restore_delaunay(VertexIndex p);
    bool must_flip(FaceIndex f, int i) const;
    void flip(FaceIndex f, int i);
    int orientation(VertexIndex a, VertexIndex b, const Point& p) const;

    std::vector<Point> point_{Point{}};        // by vertex; [0] unused (infinite)
    std::vector<PointId> info_{PointId{}};     // by vertex
    std::vector<FaceIndex> face_{kNoFace};     // by vertex: one incident face
    std::vector<FaceData> face_data_;          // by face
    std::vector<VertexIndex> collinear_;       // vertices inserted while the dimension is below 2
    std::vector<FaceIndex> to_check_;          // faces holding the new vertex, their far edge to check
    FaceIndex recent_ = kNoFace;               // a face of the vertex inserted last: where walks start
    bool safe_range_ = false;                  // see assume_safe_range
};

}  // namespace peel::detail
