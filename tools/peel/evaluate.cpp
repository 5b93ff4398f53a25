// `peel evaluate`: reads points, truth and result edges, prints the metrics.
#include "evaluate.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "options.hpp"
#include "peel/io/edge_reader.hpp"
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

}  // namespace

std::string evaluation_text(const evaluate::Evaluation& e) {
    const auto& s = e.edges;
    const auto& d = e.distance;
    std::ostringstream out;
    out << "edges (unordered id pairs, repeats once, equal points merged)\n"
        << "  truth " << s.truth << ", result " << s.result << ", matched " << s.matched << "\n"
        << "  precision " << num(s.precision) << "  recall " << num(s.recall) << "  F1 " << num(s.f1) << "\n"
        << "distance (samples every " << num(d.spacing) << " along the edges; median truth edge "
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
        << "}\n}\n";
    return out.str();
}

int run_evaluate(const std::vector<std::string_view>& argv) {
    const EvaluateArgs args = parse_evaluate(argv);
    const std::vector<Point> points = io::read_text_points(args.points);
    const std::vector<Edge> truth = io::read_edge_list(args.truth, points.size());
    const std::vector<Edge> result = io::read_edge_list(args.result, points.size());
    const evaluate::Evaluation e = evaluate::score(points, truth, result);
    std::cout << (args.json ? evaluation_json(e) : evaluation_text(e));
    return 0;
}

}  // namespace peel::cli
