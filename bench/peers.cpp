// peel_peers: runs a peer reconstruction method on a point file and writes an
// .edges file over the input ids, for bench/quality.py.
//
//   peel_peers otr|alpha INPUT -o OUTPUT.edges [--truth T.edges] [--keep F,F,...]
//
// OTR output vertices are relocated points; each is mapped to the nearest input
// point. With --truth, OTR tries every --keep fraction and alpha sweeps alpha
// and mode, keeping the best against the truth (an oracle tuning, stated in the
// bench tables). One JSON line on stdout gives the parameters used.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <string_view>

#include "peel/io/edge_reader.hpp"
#include "peel/io/error.hpp"
#include "peel/io/text_reader.hpp"
#include "peel/io/writers.hpp"
#include "peers.hpp"

namespace peel::peers {
namespace {

constexpr const char* kUsage =
    "usage: peel_peers otr|alpha INPUT -o OUTPUT.edges [--truth T.edges] [--keep F,F,...]\n"
    "  otr    CGAL Optimal_transportation_reconstruction_2, decimated to a fraction of the\n"
    "         input vertices (--keep, default 0.2; with --truth the best of the list by RMS)\n"
    "  alpha  CGAL Alpha_shape_2 boundary edges (with --truth the best alpha and mode of a\n"
    "         sweep by edge F1, else REGULARIZED at find_optimal_alpha(1))\n";

// A command line the user got wrong.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The parsed command line.
struct Args {
    std::string method, input, output, truth;
    std::vector<double> keep{0.2};
};

// Parses "0.3,0.2,0.1".
std::vector<double> parse_fractions(std::string_view text) {
    std::vector<double> out;
    std::istringstream in{std::string(text)};
    for (std::string item; std::getline(in, item, ',');) {
        char* end = nullptr;
        const double f = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || *end != '\0' || !(f > 0.0 && f <= 1.0))
            throw UsageError("--keep: expected fractions in (0, 1], got \"" + item + "\"");
        out.push_back(f);
    }
    if (out.empty()) throw UsageError("--keep: needs at least one fraction");
    return out;
}

// Parses argv.
Args parse(int argc, char** argv) {
    Args a;
    std::vector<std::string_view> positional;
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        const auto value = [&]() -> std::string_view {
            if (i + 1 >= argc) throw UsageError(std::string(arg) + " needs a value");
            return argv[++i];
        };
        if (arg == "-o" || arg == "--output") a.output = value();
        else if (arg == "--truth") a.truth = value();
        else if (arg == "--keep") a.keep = parse_fractions(value());
        else if (arg.starts_with("-")) throw UsageError("unknown option " + std::string(arg));
        else positional.push_back(arg);
    }
    if (positional.size() != 2) throw UsageError("expected a METHOD and one INPUT");
    a.method = positional[0];
    a.input = positional[1];
    if (a.method != "otr" && a.method != "alpha") throw UsageError("unknown method \"" + a.method + "\"");
    if (a.output.empty()) throw UsageError("needs -o OUTPUT");
    return a;
}

// A uniform grid of the input points for nearest-point queries.
class PointGrid {
public:
    explicit PointGrid(const std::vector<Point>& points) : points_(points) {
        double x1 = -kInf, y1 = -kInf;
        for (const Point& p : points) {
            x0_ = std::min(x0_, p.x);
            y0_ = std::min(y0_, p.y);
            x1 = std::max(x1, p.x);
            y1 = std::max(y1, p.y);
        }
        const double side = std::max({x1 - x0_, y1 - y0_, 1e-300});
        n_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(static_cast<double>(points.size()) / 2.0)));
        cell_ = side / static_cast<double>(n_) * (1.0 + 1e-9);
        start_.assign(n_ * n_ + 1, 0);
        for (const Point& p : points) ++start_[index(p) + 1];
        for (std::size_t c = 0; c < n_ * n_; ++c) start_[c + 1] += start_[c];
        ids_.resize(points.size());
        std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
        for (PointId i = 0; i < points.size(); ++i) ids_[fill[index(points[i])]++] = i;
    }

    // The id of the input point nearest to x (ties: the smallest id).
    PointId nearest(const Point& x) const {
        const std::size_t ci = axis(x.x, x0_), cj = axis(x.y, y0_);
        double best = kInf;
        PointId id = 0;
        for (std::size_t r = 0; r <= n_; ++r) {
            for (std::size_t j = cj >= r ? cj - r : 0; j <= std::min(cj + r, n_ - 1); ++j)
                for (std::size_t i = ci >= r ? ci - r : 0; i <= std::min(ci + r, n_ - 1); ++i)
                    if (std::max(dist(i, ci), dist(j, cj)) == r) scan(j * n_ + i, x, best, id);
            if (best <= static_cast<double>(r) * cell_) break;  // the next ring is at least r cells away
        }
        return id;
    }

private:
    static constexpr double kInf = std::numeric_limits<double>::infinity();
    static std::size_t dist(std::size_t a, std::size_t b) { return a > b ? a - b : b - a; }
    std::size_t axis(double v, double origin) const {
        const double k = std::floor((v - origin) / cell_);
        return k > 0.0 ? std::min(static_cast<std::size_t>(k), n_ - 1) : 0;
    }
    std::size_t index(const Point& p) const { return axis(p.y, y0_) * n_ + axis(p.x, x0_); }
    void scan(std::size_t cell, const Point& x, double& best, PointId& id) const {
        for (std::size_t k = start_[cell]; k < start_[cell + 1]; ++k) {
            const Point& p = points_[ids_[k]];
            const double d = std::hypot(p.x - x.x, p.y - x.y);
            if (d < best || (d == best && ids_[k] < id)) {
                best = d;
                id = ids_[k];
            }
        }
    }

    const std::vector<Point>& points_;
    double x0_ = kInf, y0_ = kInf, cell_ = 1.0;
    std::size_t n_ = 1;
    std::vector<std::size_t> start_;
    std::vector<PointId> ids_;
};

// Runs the method; returns the exit code.
int run(int argc, char** argv) {
    const Args args = parse(argc, argv);
    PeerInput in;
    in.points = io::read_text_points(args.input);
    if (!args.truth.empty())
        in.truth = evaluate::normalized_edges(io::read_edge_list(args.truth, in.points.size()),
                                              evaluate::canonical_ids(in.points));
    const auto t0 = std::chrono::steady_clock::now();
    const PeerOutput out = args.method == "otr" ? run_otr(in, args.keep) : run_alpha(in);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    io::write_edge_list(args.output, out.edges);
    std::cout << "{\"method\": \"" << args.method << "\", " << out.parameters << ", \"edges\": " << out.edges.size()
              << ", \"seconds\": " << seconds << "}\n";
    return 0;
}

}  // namespace

std::vector<Edge> snap_segments(const std::vector<Point>& points, const std::vector<std::pair<Point, Point>>& segments) {
    if (points.empty()) return {};
    const PointGrid grid(points);
    std::vector<Edge> edges;
    for (const auto& [p, q] : segments) {
        const PointId a = grid.nearest(p), b = grid.nearest(q);
        if (a != b) edges.push_back(make_edge(a, b));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    return edges;
}

TruthScore score_against_truth(const PeerInput& in, const std::vector<Edge>& edges, bool with_distance) {
    const auto result = evaluate::normalized_edges(edges, evaluate::canonical_ids(in.points));
    TruthScore s{evaluate::score_edges(*in.truth, result).f1, 0.0};
    if (with_distance) s.rms = evaluate::score_distance(in.points, *in.truth, result).rms;
    return s;
}

}  // namespace peel::peers

int main(int argc, char** argv) {
    try {
        return peel::peers::run(argc, argv);
    } catch (const peel::peers::UsageError& e) {
        std::cerr << "peel_peers: " << e.what() << "\n" << peel::peers::kUsage;
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "peel_peers: " << e.what() << "\n";
        return 1;
    }
}
