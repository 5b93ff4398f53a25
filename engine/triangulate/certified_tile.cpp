// Local triangulation, certification by circumdisk cells, and per-vertex Step 1/2.
//
// The local triangulation is a TileTriangulation (flat arrays, reused by the
// thread's next tile): CGAL's Delaunay triangulation of the same points.
//
// A local triangle is a global Delaunay triangle when no input point lies in
// its circumdisk (under CGAL's symbolic perturbation). Points in inserted
// cells cannot (the local triangulation is Delaunay); the points of the other
// cells the disk reaches are tested one by one with the same exact,
// perturbed in-circle predicate, and the violators are inserted. An infinite
// face is global when its edge is on the global hull; otherwise the points
// beyond it are inserted (the hull neighbours of its ends, or the nearest ring
// of cells that has such points). Certified faces stay certified: a later
// insertion cannot fall inside an empty circumdisk.
#include "engine/triangulate/certified_tile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/geometry/disk.hpp"
#include "engine/geometry/orientation.hpp"
#include "engine/geometry/edge_order.hpp"

namespace peel::detail {
namespace {

using Face = TileTriangulation::FaceIndex;
using Vertex = TileTriangulation::VertexIndex;
constexpr Vertex kInfinite = TileTriangulation::kInfinite;
constexpr std::uint8_t kCertified = 1;     // face flags: circumdisk certified empty
constexpr std::uint8_t kChecked = 8;      // handed to the star check (each tile has its own triangulation)
constexpr std::uint8_t kCheckFailed = 16; // the star check found the face not global
// Stars ahead of the one being certified whose first face is fetched into the cache.
constexpr std::size_t kPrefetchAhead = 4;

// The circumdisk of a finite face, padded by a bound on its rounding error.
// Coordinates are taken relative to one vertex and scaled by a power of two,
// so the products neither underflow nor overflow for any finite input.
Disk padded_circumdisk(const Point& p, const Point& b, const Point& q) {
    double bx = b.x - p.x, by = b.y - p.y;
    double qx = q.x - p.x, qy = q.y - p.y;
    const double extent = std::max({std::fabs(bx), std::fabs(by), std::fabs(qx), std::fabs(qy)});
    const int scale = extent > 1e-60 && extent < 1e60 ? 0 : std::ilogb(extent);
    if (scale != 0) {
        bx = std::scalbn(bx, -scale);
        by = std::scalbn(by, -scale);
        qx = std::scalbn(qx, -scale);
        qy = std::scalbn(qy, -scale);
    }
    const double b2 = bx * bx + by * by, q2 = qx * qx + qy * qy;
    const double d = 2 * (bx * qy - by * qx);
    // One division: multiplying by 1/d adds two roundings (a few 1e-16 of |u|)
    // to u, far inside the 1e-12 * condition * numerators / |d| >= 1e-12 |u| below.
    const double inv_d = 1 / d, inv_abs_d = std::fabs(inv_d);
    const double ux = (qy * b2 - by * q2) * inv_d, uy = (bx * q2 - qx * b2) * inv_d;
    const double r = std::sqrt(ux * ux + uy * uy);
    // Condition of d times the size of the numerators bounds the error of u.
    const double condition = 2 * (std::fabs(bx * qy) + std::fabs(by * qx)) * inv_abs_d;
    const double numerators = (std::fabs(qy) + std::fabs(qx)) * b2 + (std::fabs(by) + std::fabs(bx)) * q2;
    const double error = 1e-12 * condition * numerators * inv_abs_d + 1e-12 * r;
    const auto unscale = [scale](double v) { return scale == 0 ? v : std::scalbn(v, scale); };
    const double cx = p.x + unscale(ux), cy = p.y + unscale(uy);
    const double padding = unscale(error) + 1e-15 * (std::fabs(cx) + std::fabs(cy) + std::fabs(p.x) + std::fabs(p.y));
    const Disk disk{cx, cy, unscale(r) + padding};
    if (!std::isfinite(disk.cx) || !std::isfinite(disk.cy) || !std::isfinite(disk.r))
        throw NotTileable("circumcircle not representable in doubles");
    return disk;
}

// A local hull edge that is not on the global hull: points lie beyond it.
struct HullGap {
    Point p, q;
};

// Grows and certifies one tile's local triangulation.
class TilePeeler {
public:
    TilePeeler(const CellBins& bins, const HullEdges& hull, TileRect tile, TileScratch& scratch,
               const StarCheck* check)
        : bins_(bins), grid_(bins.grid), hull_(hull), points_(bins.xy), tile_(tile), scratch_(scratch),
          check_(check), dt_(scratch.triangulation) {}

    // Triangulates, certifies and offers the owned vertices' G-edges.
    TileCounts run(ShortestTwo& shortest, StarSummary& summary) {
        scratch_.next_tile();
        dt_.clear();
        dt_.assume_safe_range(bins_.in_filter_range);
        insert_block();
        collect_owned();
        if (owned_.empty()) return counts_;
        grow_to_two_dimensions();
        certify(shortest, summary);
        counts_.triangulated = dt_.vertices();
        return counts_;
    }

private:
    // The cells at Chebyshev distance k from the tile (k = 0: the tile itself), inside the grid.
    std::vector<std::uint32_t> ring_cells(std::uint32_t k) const {
        std::vector<std::uint32_t> cells;
        const long x0 = long(tile_.x0) - long(k), x1 = long(tile_.x1) - 1 + long(k);
        const long y0 = long(tile_.y0) - long(k), y1 = long(tile_.y1) - 1 + long(k);
        const auto add = [&](long x, long y) {
            if (x >= 0 && x < long(grid_.nx) && y >= 0 && y < long(grid_.ny))
                cells.push_back(std::uint32_t(y) * grid_.nx + std::uint32_t(x));
        };
        for (long y = y0; y <= y1; ++y) {
            if (k == 0 || y == y0 || y == y1) {
                for (long x = x0; x <= x1; ++x) add(x, y);
            } else {
                add(x0, y);
                add(x1, y);
            }
        }
        return cells;
    }

    // True when every grid cell is within Chebyshev distance k of the tile.
    bool covers_grid(std::uint32_t k) const {
        return tile_.x0 <= k && tile_.y0 <= k && tile_.x1 + k >= grid_.nx && tile_.y1 + k >= grid_.ny;
    }

    // Inserts every point of the given cells.
    void insert_cells(const std::vector<std::uint32_t>& cells) {
        std::vector<std::uint32_t> positions;
        for (std::uint32_t c : cells) {
            if (scratch_.cell_inserted(c)) continue;
            scratch_.mark_cell(c);
            for (std::uint32_t k = bins_.start[c]; k < bins_.start[c + 1]; ++k) positions.push_back(k);
        }
        insert_positions(positions);
    }

    // Inserts the tile and its first ring in two sweeps over the cells in
    // serpentine order: first one point of every cell (a coarse mesh of the
    // block), then the other points of each cell along its Hilbert path. Each
    // point is located from the one before, a step or two away, and falls
    // inside the mesh rather than on the edge of a growing strip.
    void insert_block() {
        const std::uint32_t x0 = tile_.x0 ? tile_.x0 - 1 : 0, y0 = tile_.y0 ? tile_.y0 - 1 : 0;
        const std::uint32_t x1 = std::min(grid_.nx, tile_.x1 + 1), y1 = std::min(grid_.ny, tile_.y1 + 1);
        for (int sweep = 0; sweep < 2; ++sweep) {
            for (std::uint32_t y = y0; y < y1; ++y) {
                const bool rightward = (y - y0) % 2 == 0;
                for (std::uint32_t i = 0; i < x1 - x0; ++i) {
                    const std::uint32_t c = y * grid_.nx + (rightward ? x0 + i : x1 - 1 - i);
                    scratch_.mark_cell(c);
                    const std::uint32_t b = bins_.start[c], e = bins_.start[c + 1];
                    if (b == e) continue;
                    const std::uint32_t middle = b + (e - b) / 2;
                    if (sweep == 0) insert_position(middle);
                    for (std::uint32_t j = 0; sweep == 1 && j < e - b; ++j) {  // the path backwards on leftward rows
                        const std::uint32_t k = rightward ? b + j : e - 1 - j;
                        if (k != middle) insert_position(k);
                    }
                }
            }
        }
    }

    // Inserts the point at bin position k.
    void insert_position(std::uint32_t k) {
        scratch_.mark_point(k);
        dt_.insert(bins_.xy[k], k);
    }

    // Inserts the points at the given bin positions (those not inserted yet),
    // their cells in Hilbert order, so that each walk starts near its point.
    void insert_positions(const std::vector<std::uint32_t>& positions) {
        std::vector<std::pair<std::uint64_t, std::uint32_t>> order;  // (Hilbert index of the cell, position)
        order.reserve(positions.size());
        std::uint32_t side = 1;
        while (side < grid_.nx || side < grid_.ny) side *= 2;
        for (std::uint32_t k : positions) {
            if (scratch_.point_inserted(k)) continue;
            scratch_.mark_point(k);
            order.emplace_back(hilbert_index(side, grid_.column(bins_.xy[k].x), grid_.row(bins_.xy[k].y)), k);
        }
        std::sort(order.begin(), order.end());
        for (const auto& [cell, k] : order) dt_.insert(bins_.xy[k], k);
    }

    // True when the point at bin position k is in the local triangulation.
    bool inserted(std::uint32_t k, std::uint32_t cell) const {
        return scratch_.cell_inserted(cell) || scratch_.point_inserted(k);
    }

    // True when point p lies in one of the tile's own cells.
    bool owns(const Point& p) const {
        const std::uint32_t col = grid_.column(p.x), row = grid_.row(p.y);
        return col >= tile_.x0 && col < tile_.x1 && row >= tile_.y0 && row < tile_.y1;
    }

    // Finds the local vertices the tile owns and decides: with a star check,
    // only the checked ones (the others, a window's halo, are decided elsewhere).
    void collect_owned() {
        for (Vertex v = 1; v <= dt_.vertices(); ++v)
            if (owns(dt_.point(v)) && (!check_ || check_->checks(dt_.info(v)))) owned_.push_back(v);
    }

    // Adds rings until the local points are not all collinear (the global set is not).
    void grow_to_two_dimensions() {
        while (dt_.dimension() < 2) {
            if (covers_grid(ring_)) throw std::logic_error("collinear tile in a non-collinear input");
            insert_cells(ring_cells(++ring_));
        }
    }

    // Inserts points until every owned vertex has a certified star, and peels
    // each star as soon as it is certified: a certified star is final (no later
    // insertion falls in an empty circumdisk), and its faces are still in cache.
    void certify(ShortestTwo& shortest, StarSummary& summary) {
        std::vector<Vertex> pending = owned_, next;
        while (!pending.empty()) {
            std::vector<std::uint32_t> violators;
            std::vector<HullGap> gaps;
            next.clear();
            for (std::size_t i = 0; i < pending.size(); ++i) {
                if (i + kPrefetchAhead < pending.size()) dt_.prefetch_star(pending[i + kPrefetchAhead]);
                const Vertex v = pending[i];
                if (star_certified(v, violators, gaps)) decide(v, shortest, summary);
                else next.push_back(v);
            }
            if (next.empty()) break;
            if (violators.empty()) violators = points_beyond(gaps);
            else violators = nearest_violators(violators);
            if (violators.empty()) throw std::logic_error("tile certification cannot make progress");
            insert_positions(violators);
            ++counts_.rounds;
            pending.swap(next);
        }
    }

    // Chebyshev distance, in cells, from the tile to cell (col, row).
    std::uint32_t ring_of_cell(long col, long row) const {
        const long dx = std::max({0L, long(tile_.x0) - col, col - long(tile_.x1) + 1});
        const long dy = std::max({0L, long(tile_.y0) - row, row - long(tile_.y1) + 1});
        return static_cast<std::uint32_t>(std::max(dx, dy));
    }

    // Chebyshev distance, in cells, from the tile to the cell of bin position k.
    std::uint32_t ring_of(std::uint32_t k) const {
        return ring_of_cell(grid_.column(bins_.xy[k].x), grid_.row(bins_.xy[k].y));
    }

    // The violators in the ring nearest to the tile. Far violators mostly come
    // from huge circumdisks of faces along the local hull; inserting the near
    // ones first destroys those faces at a fraction of the cost.
    std::vector<std::uint32_t> nearest_violators(const std::vector<std::uint32_t>& violators) const {
        std::uint32_t nearest = ~0u;
        for (std::uint32_t k : violators) nearest = std::min(nearest, ring_of(k));
        std::vector<std::uint32_t> kept;
        for (std::uint32_t k : violators)
            if (ring_of(k) == nearest) kept.push_back(k);
        return kept;
    }

    // Checks every face around v; collects violating points and hull gaps.
    bool star_certified(Vertex v, std::vector<std::uint32_t>& violators, std::vector<HullGap>& gaps) {
        bool certified = true;
        dt_.for_each_incident_face(v, [&](Face f) {
            if (dt_.is_infinite(f)) {
                if (!hull_face_certified(f, violators, gaps)) certified = false;
            } else if (!(dt_.flags(f).bits & kCertified)) {
                if (face_certified(f, violators)) dt_.flags(f).bits |= kCertified;
                else certified = false;
            }
        });
        return certified;
    }

    // True when the infinite face's edge is a global hull edge. Otherwise the
    // global hull neighbours of its ends are violators, or it is a gap to search.
    bool hull_face_certified(Face f, std::vector<std::uint32_t>& violators, std::vector<HullGap>& gaps) const {
        const int i = dt_.index(f, kInfinite);
        const PointId p = dt_.info(dt_.vertex(f, TileTriangulation::ccw(i)));
        const PointId q = dt_.info(dt_.vertex(f, TileTriangulation::cw(i)));
        if (hull_.contains(p, q)) return true;
        const Point pp = points_[p], qq = points_[q];
        bool found = false;
        for (PointId end : {p, q}) {
            hull_.for_each_neighbor(end, [&](std::uint32_t k) {
                const std::uint32_t cell = grid_.cell_of(bins_.xy[k]);
                if (!inserted(k, cell) && beyond_hull_edge(pp, qq, bins_.xy[k])) {
                    violators.push_back(k);
                    found = true;
                }
            });
        }
        if (!found) gaps.push_back(HullGap{pp, qq});
        return false;
    }

    // The points beyond any gap edge in the nearest ring of cells that has some.
    std::vector<std::uint32_t> points_beyond(const std::vector<HullGap>& gaps) {
        std::vector<std::uint32_t> found;
        for (std::uint32_t k = ring_ + 1; found.empty(); ++k) {
            if (covers_grid(k - 1)) break;
            for (std::uint32_t c : ring_cells(k)) {
                if (bins_.empty_cell(c) || scratch_.cell_inserted(c)) continue;
                for (std::uint32_t pos = bins_.start[c]; pos < bins_.start[c + 1]; ++pos) {
                    if (scratch_.point_inserted(pos)) continue;
                    for (const HullGap& g : gaps)
                        if (beyond_hull_edge(g.p, g.q, bins_.xy[pos])) {
                            found.push_back(pos);
                            break;
                        }
                }
            }
        }
        return found;
    }

    // True when no point outside the triangulation lies in f's circumdisk.
    // Otherwise one violator, from the cell nearest to the tile, is collected.
    // The violator is remembered on the face: while it is not inserted the
    // face stays uncertified without a new scan. (A face that an insertion
    // changes loses its flags, hint included; certification itself always
    // comes from a full scan.)
    bool face_certified(Face f, std::vector<std::uint32_t>& violators) {
        const std::uint32_t hint = dt_.flags(f).violator;
        if (hint != ~0u && !scratch_.point_inserted(hint)) {
            violators.push_back(hint);
            return false;
        }
        const Disk d = circumdisk(f);
        const std::uint32_t c0 = grid_.column(d.cx - d.r), c1 = grid_.column(d.cx + d.r);
        const std::uint32_t r0 = grid_.row(d.cy - d.r), r1 = grid_.row(d.cy + d.r);
        if (within_inserted_rings(c0, r0, c1, r1)) return check_certified(f, d);
        const bool violated = for_cells_by_ring(c0, r0, c1, r1, [&](std::uint32_t c) {
            if (scratch_.cell_inserted(c) || bins_.empty_cell(c) || cell_outside(d, c)) return false;
            for (std::uint32_t k = bins_.start[c]; k < bins_.start[c + 1]; ++k) {
                if (!scratch_.point_inserted(k) && within(d, bins_.xy[k]) && inside_circumcircle(f, bins_.xy[k])) {
                    violators.push_back(k);
                    dt_.flags(f).violator = k;
                    return true;
                }
            }
            return false;
        });
        return !violated && check_certified(f, d);
    }

    // Hands a face just certified, with its padded circumdisk d, to the star
    // check, if any: every owned star is checked, and d is at hand. Returns true.
    bool check_certified(Face f, const Disk& d) {
        if (check_) dt_.flags(f).bits |= check_->face(d) ? kChecked : std::uint8_t(kChecked | kCheckFailed);
        return true;
    }

    // Visits the cells of [c0, c1] x [r0, r1] outside the wholly inserted rings,
    // ring by ring outward from the tile (no sort: each ring of the box is at
    // most two row runs and two column runs); stops when visit returns true.
    template <class Visit>
    bool for_cells_by_ring(std::uint32_t c0, std::uint32_t r0, std::uint32_t c1, std::uint32_t r1, Visit visit) const {
        const long x0 = c0, x1 = c1, y0 = r0, y1 = r1;
        const long tx0 = tile_.x0, tx1 = long(tile_.x1) - 1, ty0 = tile_.y0, ty1 = long(tile_.y1) - 1;
        const long dx = std::max({0L, tx0 - x1, x0 - tx1}), dy = std::max({0L, ty0 - y1, y0 - ty1});
        const long first = std::max({dx, dy, long(ring_) + 1});
        const long last = std::max({tx0 - x0, x1 - tx1, ty0 - y0, y1 - ty1});
        const auto row_run = [&](long y, long from, long to) {
            if (y < y0 || y > y1) return false;
            for (long x = std::max(from, x0); x <= std::min(to, x1); ++x)
                if (visit(std::uint32_t(y) * grid_.nx + std::uint32_t(x))) return true;
            return false;
        };
        const auto column_run = [&](long x, long from, long to) {
            if (x < x0 || x > x1) return false;
            for (long y = std::max(from, y0); y <= std::min(to, y1); ++y)
                if (visit(std::uint32_t(y) * grid_.nx + std::uint32_t(x))) return true;
            return false;
        };
        for (long k = first; k <= last; ++k) {
            const long left = tx0 - k, right = tx1 + k, bottom = ty0 - k, top = ty1 + k;
            if (row_run(bottom, left, right) || row_run(top, left, right) || column_run(left, bottom + 1, top - 1) ||
                column_run(right, bottom + 1, top - 1))
                return true;
        }
        return false;
    }

    // True when the bounding box of the cell's points surely misses the padded disk.
    bool cell_outside(const Disk& d, std::uint32_t c) const {
        const CellBox& b = bins_.box[c];
        return !disk_reaches_box(d, b.min_x, b.min_y, b.max_x, b.max_y);
    }

    // True when the cells [c0, c1] x [r0, r1] lie in the rings around the tile that are wholly inserted.
    bool within_inserted_rings(std::uint32_t c0, std::uint32_t r0, std::uint32_t c1, std::uint32_t r1) const {
        const long ring = ring_;
        return long(c0) >= long(tile_.x0) - ring && long(c1) < long(tile_.x1) + ring && long(r0) >= long(tile_.y0) - ring &&
               long(r1) < long(tile_.y1) + ring;
    }

    // False when s is surely outside the padded disk (a cheap filter before the exact test).
    static bool within(const Disk& d, const Point& s) { return disk_reaches(d, s.x - d.cx, s.y - d.cy); }

    // Exact, perturbed in-circle test (the one the triangulation flips by).
    bool inside_circumcircle(Face f, const Point& s) const { return dt_.inside_circumcircle(f, s); }

    // The padded circumdisk of finite face f.
    Disk circumdisk(Face f) const {
        return padded_circumdisk(dt_.point(dt_.vertex(f, 0)), dt_.point(dt_.vertex(f, 1)), dt_.point(dt_.vertex(f, 2)));
    }

    // Step 1 and the two-shortest choice of Step 2 for owned vertex v, from its
    // certified star alone (docs/design.md §4-5): a spoke is removed iff it is the
    // longest edge of one of the two finite faces beside it. Each spoke key is
    // computed once and also feeds the star facts stored in the summary.
    void peel_and_store(Vertex v, ShortestTwo& shortest, StarSummary& summary) {
        counts_.flowers += peel_star(v, shortest).store(summary, dt_.info(v), scratch_.spacing);
    }

    // Peels v's star: sets its two shortest G-neighbours, counts the edges whose
    // smaller end it is, returns its scan.
    StarScan peel_star(Vertex v, ShortestTwo& shortest) {
        gather_spokes(v);
        mark_longest_spokes();
        const PointId at = dt_.info(v);
        StarScan scan(points_, at);
        NearestTwo kept(points_, at);
        for (const Spoke& s : spokes_) {
            if (s.to == kInfiniteSpoke) {
                scan.add_infinite();
                continue;
            }
            scan.add(s.to, s.length2);
            if (at < s.to) {
                counts_.delaunay_edges++;
                counts_.step1_edges += !s.removed;
            }
            if (!s.removed) kept.offer(s.to, s.length2);
        }
        shortest.assign(at, kept.first(), kept.second());
        return scan;
    }

    // Fills spokes_ with v's neighbours in counterclockwise order: spoke j and
    // spoke j+1 (cyclically) bound the j-th incident face.
    void gather_spokes(Vertex v) {
        spokes_.clear();
        centre_at_ = dt_.point(v);
        dt_.for_each_incident_face(v, [&](Face f) {
            const Vertex a = dt_.vertex(f, TileTriangulation::ccw(dt_.index(f, v)));
            if (a == kInfinite) spokes_.push_back(Spoke{kInfiniteSpoke, 0.0, false, Point{}});
            else spokes_.push_back(Spoke{dt_.info(a), squared_length(centre_at_, dt_.point(a)), false, dt_.point(a)});
        });
    }

    // Marks the spokes that are the longest edge of a finite face of the star.
    void mark_longest_spokes() {
        const std::size_t degree = spokes_.size();
        const Point c = centre_at_;
        for (std::size_t j = 0; j < degree; ++j) {
            Spoke& s = spokes_[j];
            Spoke& t = spokes_[j + 1 == degree ? 0 : j + 1];
            if (s.to == kInfiniteSpoke || t.to == kInfiniteSpoke) continue;
            const Point &ps = s.at, &pt = t.at;
            const double rim2 = squared_length(ps, pt);
            // All three comparisons, then flags: the lengths are random, so
            // branches on them would be mispredicted half the time.
            const bool t_below_s = shorter_by_length(c, pt, t.length2, c, ps, s.length2);
            const bool rim_below_s = shorter_by_length(ps, pt, rim2, c, ps, s.length2);
            const bool rim_below_t = shorter_by_length(ps, pt, rim2, c, pt, t.length2);
            s.removed |= t_below_s & rim_below_s;
            t.removed |= !t_below_s & rim_below_t;
        }
    }

    // Peels certified star v and, with a star check, checks it while its faces are in cache.
    void decide(Vertex v, ShortestTwo& shortest, StarSummary& summary) {
        peel_and_store(v, shortest, summary);
        if (check_) check_star(v);
    }

    // Hands each face of certified star v to the star check once (the finite
    // ones went when certified), then the star's verdict. A certified star is
    // final, so checking it now is checking it after the last round.
    void check_star(Vertex v) {
        bool global = true;
        dt_.for_each_incident_face(v, [&](Face f) {
            std::uint8_t& bits = dt_.flags(f).bits;
            if (!(bits & kChecked)) {
                bits |= kChecked;
                if (!face_global(f)) bits |= kCheckFailed;
            }
            global &= !(bits & kCheckFailed);
        });
        check_->star(dt_.info(v), global);
        if (!global) report_failed_star(v);
    }

    // Hands the circumdisks of a star that is not global to the star check.
    void report_failed_star(Vertex v) const {
        dt_.for_each_incident_face(v, [&](Face f) {
            if (!dt_.is_infinite(f)) check_->failed_star_face(circumdisk(f));
        });
    }

    // The star check's verdict on one face of a checked star.
    bool face_global(Face f) const {
        if (dt_.is_infinite(f)) {
            const int i = dt_.index(f, kInfinite);
            return check_->hull_edge(dt_.info(dt_.vertex(f, TileTriangulation::ccw(i))),
                                     dt_.info(dt_.vertex(f, TileTriangulation::cw(i))));
        }
        return check_->face(circumdisk(f));
    }

    // One spoke of an owned vertex's star: the neighbour, the spoke's squared length, whether Step 1 removes it.
    struct Spoke {
        PointId to;  // kInfiniteSpoke: the infinite vertex
        double length2;
        bool removed;
        Point at;  // the neighbour's coordinates (the triangulation's copy, in cache)
    };
    static constexpr PointId kInfiniteSpoke = ShortestTwo::kNone;

    const CellBins& bins_;
    const Grid& grid_;
    const HullEdges& hull_;
    std::span<const Point> points_;  // coordinates by bin position (the vertex info)
    TileRect tile_;
    TileScratch& scratch_;
    const StarCheck* check_;  // the streaming path's window check, or null
    TileTriangulation& dt_;   // the thread's, emptied for each tile
    std::vector<Vertex> owned_;
    std::vector<Spoke> spokes_;    // the star being peeled
    Point centre_at_;              // its centre
    std::uint32_t ring_ = 1;  // rings around the tile that are wholly inserted
    TileCounts counts_;
};

}  // namespace

// Splits the cells of `within` into square blocks of cells holding about tile_points points each.
std::vector<TileRect> make_tiles(TileRect within, double tile_points) {
    const auto side = static_cast<std::uint32_t>(std::max(1.0, std::round(std::sqrt(tile_points / kPointsPerCell))));
    std::vector<TileRect> tiles;
    for (std::uint32_t y = within.y0; y < within.y1; y += side)
        for (std::uint32_t x = within.x0; x < within.x1; x += side)
            tiles.push_back(TileRect{x, y, std::min(within.x1, x + side), std::min(within.y1, y + side)});
    return tiles;
}

TileCounts peel_tile(const CellBins& bins, const HullEdges& hull, TileRect tile, TileScratch& scratch,
                     ShortestTwo& shortest, StarSummary& summary, const StarCheck* check) {
    return TilePeeler(bins, hull, tile, scratch, check).run(shortest, summary);
}

}  // namespace peel::detail
