// Shared test helpers.
#include "test_support.hpp"

#include "peel/generate/scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "peel/delaunay.hpp"
#include "retained_delaunay.hpp"

namespace peel::testing {
namespace {

// Degree of every point in an edge list.
std::vector<int> degrees(std::size_t n, std::span<const Edge> edges) {
    std::vector<int> degree(n, 0);
    for (const Edge& e : edges) {
        ++degree[e.a];
        ++degree[e.b];
    }
    return degree;
}

// Even-odd point-in-polygon test (brute force, for checking nesting).
bool inside(std::span<const Point> points, std::span<const PointId> ring, const Point& p) {
    bool in = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const Point& a = points[ring[i]];
        const Point& b = points[ring[j]];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

// The edges walked by the curves, each ordered, sorted.
std::vector<Edge> curve_edges(const Curves& curves) {
    std::vector<Edge> walked;
    for (std::size_t c = 0; c < curves.size(); ++c) {
        const auto ids = curves.vertices(c);
        for (std::size_t i = 0; i + 1 < ids.size(); ++i) walked.push_back(make_edge(ids[i], ids[i + 1]));
        if (curves.info[c].kind == CurveKind::closed) walked.push_back(make_edge(ids.back(), ids.front()));
    }
    std::sort(walked.begin(), walked.end());
    return walked;
}

// Checks the edge list itself: sorted, unique, a<b, not touching duplicates or
// removed points, degree <= 2 (without ϑ), Delaunay edges of the retained set.
void verify_edges(std::span<const Point> points, const Reconstruction& r) {
    REQUIRE(std::is_sorted(r.edges.begin(), r.edges.end()));
    REQUIRE(std::adjacent_find(r.edges.begin(), r.edges.end()) == r.edges.end());
    const auto skipped = unseen_ids(points.size(), r);
    const auto bad_edge = [&](const Edge& e) {
        return e.a >= e.b || e.b >= points.size() || skipped[e.a] || skipped[e.b];
    };
    REQUIRE(std::none_of(r.edges.begin(), r.edges.end(), bad_edge));
    const auto degree = degrees(points.size(), r.edges);
    if (r.stats.crossings.theta == 0.0)
        REQUIRE(std::all_of(degree.begin(), degree.end(), [](int d) { return d <= 2; }));
    if (points.size() <= 200000) {
        const auto dt = retained_delaunay_edges(points, r);
        REQUIRE(std::includes(dt.begin(), dt.end(), r.edges.begin(), r.edges.end()));
    }
}

// Checks the duplicate list: each repeats the coordinates of a smaller id.
void verify_duplicates(std::span<const Point> points, const Reconstruction& r) {
    std::map<std::pair<double, double>, PointId> first;
    std::vector<PointId> expected;
    for (PointId i = 0; i < points.size(); ++i)
        if (!first.emplace(std::make_pair(points[i].x, points[i].y), i).second) expected.push_back(i);
    REQUIRE(r.duplicates == expected);
}

// Checks curves against edges, isolated points, orientation and nesting.
void verify_curves(std::span<const Point> points, const Reconstruction& r) {
    REQUIRE(curve_edges(r.curves) == r.edges);
    const auto degree = degrees(points.size(), r.edges);
    const auto skipped = skipped_ids(points.size(), r);
    std::vector<PointId> isolated;
    for (PointId i = 0; i < points.size(); ++i)
        if (degree[i] == 0 && !skipped[i]) isolated.push_back(i);
    REQUIRE(r.isolated == isolated);
    std::size_t closed_vertices = 0, bad_curves = 0, bad_orientation = 0;
    for (std::size_t c = 0; c < r.curves.size(); ++c) {
        const CurveInfo& info = r.curves.info[c];
        if (info.kind == CurveKind::open) {
            bad_curves += info.count < 2 || info.depth != -1;
            continue;
        }
        const int parent_depth = info.parent >= 0 ? r.curves.info[info.parent].depth : -1;
        bad_curves += info.count < 3 || info.depth < 0 || parent_depth != info.depth - 1;
        const double area2 = signed_area2(r.curves, c, points);
        if (std::isfinite(area2) && area2 != 0.0) bad_orientation += (area2 > 0) != (info.depth % 2 == 0);
        closed_vertices += info.count;
    }
    REQUIRE(bad_curves == 0);
    REQUIRE(bad_orientation == 0);
    if (closed_vertices > 20000) return;
    for (std::size_t c = 0; c < r.curves.size(); ++c) {
        if (r.curves.info[c].kind != CurveKind::closed) continue;
        const Point& probe = points[r.curves.vertices(c)[0]];
        int containing = 0;
        for (std::size_t d = 0; d < r.curves.size(); ++d)
            if (d != c && r.curves.info[d].kind == CurveKind::closed && inside(points, r.curves.vertices(d), probe))
                ++containing;
        REQUIRE(containing == r.curves.info[c].depth);
    }
}

// Checks components (curves that share a vertex share the smallest index
// among them), junctions, and the faces: oriented rings of output edges, each
// shell through a junction, as many as Euler's formula leaves once the closed
// curves' own faces are counted (bounded faces = E - V + components).
void verify_faces(std::span<const Point> points, const Reconstruction& r) {
    std::map<PointId, std::size_t> component_at;
    std::set<std::size_t> components;
    for (std::size_t c = 0; c < r.curves.size(); ++c) {
        const std::size_t component = r.curves.info[c].component;
        REQUIRE(component <= c);
        REQUIRE(r.curves.info[component].component == component);
        components.insert(component);
        for (PointId v : r.curves.vertices(c)) {
            const auto [at, fresh] = component_at.emplace(v, component);
            REQUIRE(at->second == component);
        }
    }
    const auto degree = degrees(points.size(), r.edges);
    std::vector<PointId> junctions;
    for (PointId v = 0; v < points.size(); ++v)
        if (degree[v] >= 3) junctions.push_back(v);
    REQUIRE(r.junctions == junctions);
    if (junctions.empty()) {
        REQUIRE(r.faces.empty());
        return;
    }
    const std::set<Edge> edges(r.edges.begin(), r.edges.end());
    const auto ring_on_edges = [&](const std::vector<PointId>& ring) {
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const PointId a = ring[i], b = ring[(i + 1) % ring.size()];
            if (!edges.count(Edge{std::min(a, b), std::max(a, b)})) return false;
        }
        return std::set<PointId>(ring.begin(), ring.end()).size() == ring.size();
    };
    for (const Face& face : r.faces) {
        REQUIRE(ring_on_edges(face.shell));
        REQUIRE(ring_area2(face.shell, points) > 0);
        REQUIRE(std::any_of(face.shell.begin(), face.shell.end(), [&](PointId v) { return degree[v] >= 3; }));
        REQUIRE(face.component == component_at.at(face.shell[0]));
        for (const std::vector<PointId>& hole : face.holes) {
            REQUIRE(ring_on_edges(hole));
            REQUIRE(ring_area2(hole, points) < 0);
        }
    }
    std::size_t vertices = 0;
    for (PointId v = 0; v < points.size(); ++v) vertices += degree[v] > 0;
    const std::size_t bounded = r.edges.size() + components.size() - vertices;
    REQUIRE(r.faces.size() == bounded - r.stats.curves.closed);
}

// Checks the counts in the stats.
void verify_stats(std::span<const Point> points, const Reconstruction& r) {
    const Stats& s = r.stats;
    REQUIRE(s.input.points == points.size());
    REQUIRE(s.input.duplicates == r.duplicates.size());
    REQUIRE(s.input.vertices + s.input.duplicates == s.input.points);
    REQUIRE(s.edges.output == r.edges.size());
    REQUIRE(s.edges.step1 <= s.edges.delaunay);
    REQUIRE(s.edges.output - s.crossings.added_edges <= s.edges.step1);
    REQUIRE(s.filtered.dropped_edges <= s.edges.step1);
    REQUIRE(s.mu.simplified_away == r.removed.size());
    REQUIRE(s.mu.centres == r.centres.size());
    REQUIRE(std::is_sorted(r.removed.begin(), r.removed.end()));
    REQUIRE(std::is_sorted(r.centres.begin(), r.centres.end()));
    REQUIRE(s.outliers.taken_out == r.outliers.size());
    REQUIRE(std::adjacent_find(r.outliers.begin(), r.outliers.end(), std::greater_equal<>()) == r.outliers.end());
    REQUIRE(std::includes(r.isolated.begin(), r.isolated.end(), r.outliers.begin(), r.outliers.end()));
    REQUIRE((s.outliers.rounds == 0) == r.outliers.empty());
    REQUIRE(s.noise.flower_vertices <= s.input.vertices);
    REQUIRE(s.noise.dense_flower_vertices <= s.noise.dense_vertices);
    REQUIRE(s.noise.dense_same_side_vertices <= s.noise.dense_vertices);
    REQUIRE(s.curves.isolated_points == r.isolated.size());
    REQUIRE(s.curves.closed + s.curves.open == r.curves.size());
}

}  // namespace

void verify_reconstruction(std::span<const Point> points, const Reconstruction& r) {
    verify_edges(points, r);
    verify_duplicates(points, r);
    verify_curves(points, r);
    verify_faces(points, r);
    verify_stats(points, r);
}

bool same_result(const Reconstruction& a, const Reconstruction& b) {
    const auto same_info = [](const CurveInfo& l, const CurveInfo& r) {
        return l.kind == r.kind && l.first == r.first && l.count == r.count && l.depth == r.depth &&
               l.parent == r.parent && l.component == r.component;
    };
    const auto same_face = [](const Face& l, const Face& r) {
        return l.shell == r.shell && l.holes == r.holes && l.component == r.component;
    };
    // Every count but the tiling work, which differs between paths that give the same bytes.
    const Stats& s = a.stats;
    const Stats& t = b.stats;
    const bool same_counts = s.input == t.input && s.edges == t.edges && s.curves == t.curves && s.noise == t.noise &&
                             s.mu == t.mu && s.crossings == t.crossings && s.filtered == t.filtered &&
                             s.outliers == t.outliers;
    return same_counts && a.edges == b.edges && a.curves.ids == b.curves.ids &&
           std::equal(a.curves.info.begin(), a.curves.info.end(), b.curves.info.begin(), b.curves.info.end(),
                      same_info) &&
           a.isolated == b.isolated && a.duplicates == b.duplicates && a.junctions == b.junctions &&
           std::equal(a.faces.begin(), a.faces.end(), b.faces.begin(), b.faces.end(), same_face) &&
           a.centres == b.centres && a.removed == b.removed && a.outliers == b.outliers &&
           a.refined.points == b.refined.points && a.refined.curves.ids == b.refined.curves.ids &&
           std::equal(a.refined.curves.info.begin(), a.refined.curves.info.end(), b.refined.curves.info.begin(),
                      b.refined.curves.info.end(), same_info);
}

std::vector<Point> scene(const char* kind, std::size_t n, std::uint64_t seed, double noise, double outliers) {
    return generate::generate_scene({kind, n, seed, noise, outliers}).points;
}

std::vector<PointId> permutation(std::size_t n, std::uint64_t seed) {
    std::vector<PointId> perm(n);
    std::iota(perm.begin(), perm.end(), PointId{0});
    std::mt19937_64 rng(seed);
    for (std::size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[rng() % i]);
    return perm;
}

std::vector<Point> permuted(std::span<const Point> points, std::span<const PointId> perm) {
    std::vector<Point> out(points.size());
    for (std::size_t i = 0; i < perm.size(); ++i) out[i] = points[perm[i]];
    return out;
}

std::vector<std::pair<Point, Point>> edge_geometry(std::span<const Point> points, std::span<const Edge> edges) {
    std::vector<std::pair<Point, Point>> geometry;
    for (const Edge& e : edges) {
        Point p = points[e.a], q = points[e.b];
        if (lex_less(q, p)) std::swap(p, q);
        geometry.emplace_back(p, q);
    }
    std::sort(geometry.begin(), geometry.end(), [](const auto& l, const auto& r) {
        if (l.first != r.first) return lex_less(l.first, r.first);
        return lex_less(l.second, r.second);
    });
    return geometry;
}

namespace {

// This process's scratch folder, removed when the process ends.
struct ScratchFolder {
    std::string path = std::string(PEEL_TEST_TMP) + "/" + std::to_string(::getpid());
    ScratchFolder() { std::filesystem::create_directories(path); }
    ~ScratchFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
};

}  // namespace

// Each test process gets its own folder: CTest runs the cases of one binary in parallel, and two
// cases that wrote the same scratch name raced (one removed the file the other was about to read).
std::string temp_path(const std::string& name) {
    static const ScratchFolder folder;
    return folder.path + "/" + name;
}

// Removes what a name used before left, then makes the folder.
std::string fresh_folder(const std::string& name) {
    const std::string dir = temp_path(name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string isolated_temp_path(const std::string& name) { return fresh_folder(name) + "/" + name; }

std::vector<std::string> temporaries_in(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.path().filename().string().find(".peel-tmp-") != std::string::npos)
            names.push_back(entry.path().filename().string());
    return names;
}

std::string write_temp(const std::string& name, const std::string& bytes) {
    const std::string path = temp_path(name);
    write_file(path, bytes);
    return path;
}

ProcessResult run_peel(const std::string& arguments) {
    const std::string command = std::string("'") + PEEL_BINARY + "' " + arguments + " 2>&1";
    ProcessResult result;
    FILE* pipe = popen(command.c_str(), "r");
    REQUIRE(pipe != nullptr);
    char buffer[4096];
    std::size_t n;
    while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
    const int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    INFO("reading " << path);
    REQUIRE(in.good());
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

void write_file(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

}  // namespace peel::testing
