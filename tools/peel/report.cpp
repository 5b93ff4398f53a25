// Renders run statistics as a JSON report and a human summary.
#include "report.hpp"

#include <cstdio>
#include <sstream>

namespace peel::cli {
namespace {

// A JSON string literal.
std::string quoted(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\', out += c;
        else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else out += c;
    }
    return out + "\"";
}

// The counts of a run as (name, value) pairs, in report order.
std::vector<std::pair<const char*, std::size_t>> counts(const Stats& s) {
    return {{"points_read", s.points},       {"duplicates", s.duplicates},
            {"vertices", s.vertices},        {"delaunay_edges", s.delaunay_edges},
            {"step1_edges", s.step1_edges},  {"output_edges", s.output_edges},
            {"closed_curves", s.closed_curves}, {"open_curves", s.open_curves},
            {"holes", s.holes},              {"isolated_points", s.isolated_points},
            {"tiles", s.tiles},              {"triangulated_points", s.triangulated_points},
            {"certification_rounds", s.certification_rounds}, {"dropped_curves", s.dropped_curves},
            {"dropped_edges", s.dropped_edges}, {"outliers", s.outliers},
            {"outlier_rounds", s.outlier_rounds}};
}

// The noise and crossing facts as (name, JSON value) pairs, in report order.
std::vector<std::pair<const char*, std::string>> stage_facts(const Stats& s) {
    const auto number = [](double v) {
        std::ostringstream out;
        out.precision(17);
        out << v;
        return out.str();
    };
    const double fraction = s.vertices ? double(s.flower_vertices) / double(s.vertices) : 0.0;
    return {{"flower_vertices", std::to_string(s.flower_vertices)},
            {"flower_fraction", number(fraction)},
            {"dense_vertices", std::to_string(s.dense_vertices)},
            {"dense_flower_vertices", std::to_string(s.dense_flower_vertices)},
            {"noise_detected", s.noise_detected ? "true" : "false"},
            {"median_spacing", number(s.median_spacing)},
            {"mu", number(s.mu)},
            {"centres", std::to_string(s.centres)},
            {"simplified_away", std::to_string(s.simplified_away)},
            {"retained_flower_vertices", std::to_string(s.retained_flower_vertices)},
            {"theta", number(s.theta)},
            {"curve_ends", std::to_string(s.curve_ends)},
            {"crossing_edges", std::to_string(s.crossing_edges)},
            {"junctions", std::to_string(s.junctions)},
            {"loose_ends", std::to_string(s.loose_ends)}};
}

// The outlier note of the summary: how many isolated points --drop-chains took out, in how many rounds.
std::string outlier_text(const Stats& s) {
    if (s.outlier_rounds == 0) return "";
    return " (" + std::to_string(s.outliers) + " of the isolated points taken out as outliers in " +
           std::to_string(s.outlier_rounds) + (s.outlier_rounds == 1 ? " round)" : " rounds)");
}

// Sum of all stage times.
double total_seconds(const Stats& s) {
    double total = 0.0;
    for (const StageTime& t : s.stages) total += t.seconds;
    return total;
}

}  // namespace

std::string report_json(const ReconstructArgs& args, const Stats& stats) {
    std::ostringstream out;
    out.precision(6);
    out << "{\n  \"command\": \"reconstruct\",\n  \"input\": " << quoted(args.inputs.front())
        << ",\n  \"inputs\": [";
    for (std::size_t i = 0; i < args.inputs.size(); ++i) out << (i ? ", " : "") << quoted(args.inputs[i]);
    out << "],\n  \"options\": {";
    const auto& table = reconstruct_options();
    for (std::size_t i = 0; i < table.size(); ++i)
        out << (i ? ", " : "") << quoted(table[i].name.substr(2)) << ": " << quoted(table[i].show(args));
    out << "},\n  \"counts\": {";
    const auto rows = counts(stats);
    for (std::size_t i = 0; i < rows.size(); ++i)
        out << (i ? ", " : "") << "\n    " << quoted(rows[i].first) << ": " << rows[i].second;
    out << "\n  },\n  \"noise_and_crossings\": {";
    const auto facts = stage_facts(stats);
    for (std::size_t i = 0; i < facts.size(); ++i)
        out << (i ? ", " : "") << "\n    " << quoted(facts[i].first) << ": " << facts[i].second;
    out << "\n  },\n  \"seconds\": {";
    for (std::size_t i = 0; i < stats.stages.size(); ++i)
        out << (i ? ", " : "") << "\n    " << quoted(stats.stages[i].name) << ": " << stats.stages[i].seconds;
    out << (stats.stages.empty() ? "" : ",") << "\n    \"total\": " << total_seconds(stats) << "\n  }\n}\n";
    return out.str();
}

std::string noise_text(const Stats& stats) {
    std::ostringstream out;
    out.precision(3);
    const double percent =
        stats.dense_vertices ? 100.0 * double(stats.dense_flower_vertices) / double(stats.dense_vertices) : 0.0;
    out << "peel: noise: " << stats.flower_vertices << " flower vertices (" << percent << " % of the dense ones), "
        << (stats.noise_detected ? "noise detected" : "no noise detected");
    if (stats.mu > 0.0)
        out << "; mu " << stats.mu << ": " << stats.centres << " centres, " << stats.simplified_away
            << " points simplified away";
    out << "\n";
    if (stats.theta > 0.0 || stats.curve_ends > 0)
        out << "peel: crossings: theta " << stats.theta << ", " << stats.curve_ends << " curve ends, "
            << stats.crossing_edges << " edges added, " << stats.junctions << " junctions, " << stats.loose_ends
            << " loose ends\n";
    return out.str();
}

std::string summary_text(const ReconstructArgs& args, const Stats& stats) {
    std::ostringstream out;
    out.precision(3);
    out << "peel: " << stats.points << " points (" << stats.duplicates << " duplicates), "
        << stats.delaunay_edges << " Delaunay edges, " << stats.step1_edges << " after step 1, "
        << stats.output_edges << " output edges\n"
        << "peel: " << stats.closed_curves << " closed curves (" << stats.holes << " holes), "
        << stats.open_curves << " open curves, " << stats.isolated_points << " isolated points"
        << (stats.dropped_curves ? ", " + std::to_string(stats.dropped_curves) + " chains dropped" : std::string())
        << outlier_text(stats)
        << "\n" << noise_text(stats)
        << "peel: " << (stats.tiles ? std::to_string(stats.tiles) + " tiles, " : std::string("global path, "))
        << std::fixed << total_seconds(stats) << " s;";
    for (const StageTime& t : stats.stages) out << " " << t.name << " " << t.seconds;
    out << "\npeel: wrote " << args.output << "\n";
    return out.str();
}

}  // namespace peel::cli
