// `peel evaluate`: reads points, truth and result edges, prints the metrics.
#include "evaluate.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "options.hpp"
#include "peel/io/edge_reader.hpp"
#include "peel/io/error.hpp"
#include "peel/io/text_reader.hpp"

namespace peel::cli {
namespace {

// A number for the text report: 6 significant digits, "inf" when infinite.
std::string num(double v) {
    if (std::isinf(v)) return "inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// A number for JSON: shortest round trip, null when not finite.
std::string json_num(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// One topology object.
std::string topology_json(const evaluate::Topology& t) {
    std::ostringstream out;
    out << "{\"components\": " << t.components << ", \"closed\": " << t.closed << ", \"open\": " << t.open
        << ", \"holes\": " << t.holes << ", \"junctions\": " << t.junctions << ", \"crossings\": " << t.crossings
        << "}";
    return out.str();
}

// One direction of the distance as JSON.
std::string one_sided_json(const evaluate::OneSided& s) {
    return "{\"max\": " + json_num(s.max) + ", \"rms\": " + json_num(s.rms) +
           ", \"samples\": " + std::to_string(s.samples) + "}";
}

// One row of the topology table.
void topology_row(std::ostringstream& out, const char* name, std::size_t truth, std::size_t result) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "  %-16s %10zu %10zu\n", name, truth, result);
    out << buf;
}

// A result given as peel's .csv: its curves on their own vertices (refined ones
// included) and, where every vertex is an input point, as input id pairs.
struct CurveTable {
    std::vector<Point> points;
    std::vector<Edge> edges;                    // into points
    std::optional<std::vector<Edge>> id_edges;  // into the input points
};

// The cells of one .csv line.
std::vector<std::string_view> cells_of(std::string_view line) {
    std::vector<std::string_view> cells;
    for (std::size_t at = 0;;) {
        const std::size_t comma = line.find(',', at);
        cells.push_back(line.substr(at, comma - at));
        if (comma == std::string_view::npos) return cells;
        at = comma + 1;
    }
}

// Reads the curves of a peel .csv (curve,kind,order,point,x,y[,...]); input_points: the input's size.
CurveTable read_curve_table(const std::string& path, std::size_t input_points) {
    std::ifstream in(path);
    if (!in) throw io::IoError(path, 0, "cannot open");
    std::string line;
    if (!std::getline(in, line) || !line.starts_with("curve,kind,order,point,x,y"))
        throw io::IoError(path, 1, "not a peel curve table (its header is not curve,kind,order,point,x,y...)");
    CurveTable table;
    std::vector<Edge> ids;
    bool input_ids = true;
    std::string curve, kind;
    std::size_t first = 0, line_number = 1;
    PointId first_id = 0, last_id = 0;
    const auto close_curve = [&] {
        if (kind != "outer" && kind != "hole") return;
        const auto n = static_cast<PointId>(table.points.size());
        if (n - first <= 2) return;
        table.edges.push_back(Edge{n - 1, static_cast<PointId>(first)});
        ids.push_back(Edge{last_id, first_id});
    };
    while (std::getline(in, line)) {
        ++line_number;
        if (line.empty()) continue;
        const std::vector<std::string_view> cells = cells_of(line);
        double x = 0, y = 0;
        unsigned long long point = 0;
        const auto number = [](std::string_view t, auto& v) {
            return std::from_chars(t.data(), t.data() + t.size(), v).ec == std::errc{};
        };
        if (cells.size() < 6 || !number(cells[3], point) || !number(cells[4], x) || !number(cells[5], y))
            throw io::IoError(path, line_number, "not a curve row (curve,kind,order,point,x,y): \"" + line + "\"");
        if (cells[1] == "isolated") continue;
        const auto id = static_cast<PointId>(point);
        input_ids = input_ids && point < input_points;
        if (cells[0] != curve) {
            close_curve();
            curve = cells[0];
            kind = cells[1];
            first = table.points.size();
            first_id = id;
        } else {
            const auto n = static_cast<PointId>(table.points.size());
            table.edges.push_back(Edge{n - 1, n});
            ids.push_back(Edge{std::min(last_id, id), std::max(last_id, id)});
        }
        table.points.push_back({x, y});
        last_id = id;
    }
    close_curve();
    if (input_ids) table.id_edges = std::move(ids);
    return table;
}

}  // namespace

std::string evaluation_text(const evaluate::Evaluation& e) {
    const auto& s = e.edges;
    const auto& d = e.distance;
    std::ostringstream out;
    if (e.edges_scored)
        out << "edges (unordered id pairs, repeats once, equal points merged)\n"
            << "  truth " << s.truth << ", result " << s.result << ", matched " << s.matched << "\n"
            << "  precision " << num(s.precision) << "  recall " << num(s.recall) << "  F1 " << num(s.f1) << "\n";
    else
        out << "(edges not scored: the result's vertices are not input points)\n";
    out << "distance (samples every " << num(d.spacing) << " along the edges; median truth edge "
        << num(d.median_truth_edge) << ")\n"
        << "  Hausdorff " << num(d.hausdorff) << "  RMS " << num(d.rms) << "\n"
        << "  result -> truth: max " << num(d.result_to_truth.max) << ", RMS " << num(d.result_to_truth.rms)
        << " (" << d.result_to_truth.samples << " samples)\n"
        << "  truth -> result: max " << num(d.truth_to_result.max) << ", RMS " << num(d.truth_to_result.rms)
        << " (" << d.truth_to_result.samples << " samples)\n"
        << "topology              truth     result\n";
    topology_row(out, "components", e.truth.components, e.result.components);
    topology_row(out, "closed curves", e.truth.closed, e.result.closed);
    topology_row(out, "open curves", e.truth.open, e.result.open);
    topology_row(out, "holes", e.truth.holes, e.result.holes);
    topology_row(out, "junctions", e.truth.junctions, e.result.junctions);
    topology_row(out, "crossings", e.truth.crossings, e.result.crossings);
    if (e.rings)
        out << "rings (against the clean points: band " << num(e.rings->band) << ", reach " << num(e.rings->reach)
            << ")\n  " << e.rings->recovered << " of " << e.rings->rings << " closed truth curves recovered as one ring, "
            << e.rings->fragments << " open result curves\n";
    return out.str();
}

std::string evaluation_json(const evaluate::Evaluation& e) {
    const auto& s = e.edges;
    const auto& d = e.distance;
    std::ostringstream out;
    out << "{\n  \"edges\": {\"truth\": " << s.truth << ", \"result\": " << s.result << ", \"matched\": " << s.matched
        << ", \"precision\": " << json_num(s.precision) << ", \"recall\": " << json_num(s.recall)
        << ", \"f1\": " << json_num(s.f1) << "},\n"
        << "  \"distance\": {\"hausdorff\": " << json_num(d.hausdorff) << ", \"rms\": " << json_num(d.rms)
        << ", \"spacing\": " << json_num(d.spacing) << ", \"median_truth_edge\": " << json_num(d.median_truth_edge)
        << ",\n    \"result_to_truth\": " << one_sided_json(d.result_to_truth)
        << ",\n    \"truth_to_result\": " << one_sided_json(d.truth_to_result) << "},\n"
        << "  \"topology\": {\"truth\": " << topology_json(e.truth) << ",\n    \"result\": " << topology_json(e.result)
        << "}";
    if (e.rings)
        out << ",\n  \"rings\": {\"rings\": " << e.rings->rings << ", \"recovered\": " << e.rings->recovered
            << ", \"fragments\": " << e.rings->fragments << ", \"band\": " << json_num(e.rings->band)
            << ", \"reach\": " << json_num(e.rings->reach) << "}";
    out << ",\n  \"edges_scored\": " << (e.edges_scored ? "true" : "false") << "\n}\n";
    return out.str();
}

int run_evaluate(const std::vector<std::string_view>& argv) {
    const EvaluateArgs args = parse_evaluate(argv);
    const std::vector<Point> points = io::read_text_points(args.points);
    const std::vector<Edge> truth = io::read_edge_list(args.truth, points.size());
    std::vector<Point> clean;
    if (!args.clean.empty()) {
        clean = io::read_text_points(args.clean);
        if (clean.size() != points.size())
            throw io::IoError(args.clean, 0, "holds " + std::to_string(clean.size()) + " points, " + args.points +
                                                 " holds " + std::to_string(points.size()));
    }
    const bool table = args.result.ends_with(".csv");
    if (table && clean.empty()) throw UsageError("a .csv result (curves on their own vertices) needs --clean");
    evaluate::Evaluation e;
    if (table) {
        const CurveTable t = read_curve_table(args.result, points.size());
        const auto id_edges = t.id_edges ? std::optional<std::span<const Edge>>(*t.id_edges) : std::nullopt;
        e = evaluate::score(points, clean, truth, t.points, t.edges, id_edges);
    } else {
        const std::vector<Edge> result = io::read_edge_list(args.result, points.size());
        e = clean.empty() ? evaluate::score(points, truth, result) : evaluate::score(points, clean, truth, points, result, result);
    }
    std::cout << (args.json ? evaluation_json(e) : evaluation_text(e));
    return 0;
}

}  // namespace peel::cli
