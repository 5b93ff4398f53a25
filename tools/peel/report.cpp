// Renders run statistics as a JSON report and a human summary.
#include "report.hpp"

#include <cstdio>
#include <sstream>

namespace peel::cli {
std::string json_string(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

namespace {


// The counts of a run as (name, value) pairs, in report order.
std::vector<std::pair<const char*, std::size_t>> counts(const Stats& s) {
    return {{"points_read", s.input.points},
            {"duplicates", s.input.duplicates},
            {"vertices", s.input.vertices},
            {"delaunay_edges", s.edges.delaunay},
            {"step1_edges", s.edges.step1},
            {"output_edges", s.edges.output},
            {"closed_curves", s.curves.closed},
            {"open_curves", s.curves.open},
            {"holes", s.curves.holes},
            {"isolated_points", s.curves.isolated_points},
            {"tiles", s.tiling.tiles},
            {"triangulated_points", s.tiling.triangulated_points},
            {"certification_rounds", s.tiling.certification_rounds},
            {"dropped_curves", s.filtered.dropped_curves},
            {"dropped_edges", s.filtered.dropped_edges},
            {"jump_edges", s.filtered.jump_edges},
            {"outliers", s.outliers.taken_out},
            {"outlier_rounds", s.outliers.rounds}};
}

// The noise and crossing facts as (name, JSON value) pairs, in report order.
std::vector<std::pair<const char*, std::string>> stage_facts(const Stats& s) {
    const auto number = [](double v) {
        std::ostringstream out;
        out.precision(17);
        out << v;
        return out.str();
    };
    const NoiseStats& noise = s.noise;
    const MuStats& mu = s.mu;
    const CrossingStats& crossings = s.crossings;
    const double fraction = s.input.vertices ? double(noise.flower_vertices) / double(s.input.vertices) : 0.0;
    return {{"flower_vertices", std::to_string(noise.flower_vertices)},
            {"flower_fraction", number(fraction)},
            {"dense_vertices", std::to_string(noise.dense_vertices)},
            {"dense_flower_vertices", std::to_string(noise.dense_flower_vertices)},
            {"dense_same_side_vertices", std::to_string(noise.dense_same_side_vertices)},
            {"noise_detected", noise.detected ? "true" : "false"},
            {"median_spacing", number(noise.median_spacing)},
            {"mu", number(mu.distance)},
            {"centres", std::to_string(mu.centres)},
            {"simplified_away", std::to_string(mu.simplified_away)},
            {"uncovered_kept", std::to_string(mu.uncovered)},
            {"net_centres", std::to_string(mu.net_centres)},
            {"mu_choice", json_string(mu.choice)},
            {"refined_vertices", std::to_string(mu.refined_vertices)},
            {"retained_flower_vertices", std::to_string(mu.retained_flower_vertices)},
            {"theta", number(crossings.theta)},
            {"curve_ends", std::to_string(crossings.curve_ends)},
            {"crossing_edges", std::to_string(crossings.added_edges)},
            {"junctions", std::to_string(crossings.junctions)},
            {"faces", std::to_string(crossings.faces)},
            {"loose_ends", std::to_string(crossings.loose_ends)},
            {"outlier_edge_ratio", number(s.outliers.edge_ratio)},
            {"outlier_chains", s.outliers.chains ? "true" : "false"}};
}

// The outlier note of the summary: how many isolated points --drop-chains took out, in how many rounds.
std::string outlier_text(const OutlierStats& s) {
    if (s.rounds == 0) return "";
    return " (" + std::to_string(s.taken_out) + " of the isolated points taken out as outliers in " +
           std::to_string(s.rounds) + (s.rounds == 1 ? " round)" : " rounds)");
}

// The streaming run's counts as (name, value) pairs, in report order.
std::vector<std::pair<const char*, std::size_t>> stream_counts(const StreamStats& s) {
    return {{"points_read", s.points},       {"duplicates", s.duplicates},
            {"vertices", s.vertices},        {"output_edges", s.output_edges},
            {"blocks", s.blocks},            {"windows", s.windows},
            {"regrown_windows", s.regrown},  {"window_points", s.window_points},
            {"largest_window", s.largest_window}, {"hull_vertices", s.hull_vertices},
            {"spill_bytes", static_cast<std::size_t>(s.spill_bytes)},
            {"closed_curves", s.closed_curves},   {"open_curves", s.open_curves},
            {"holes", s.holes},                   {"isolated_points", s.isolated_points},
            {"fell_back_in_memory", s.fell_back ? 1u : 0u}};
}

// The report's opening: command, inputs and options.
void report_head(std::ostringstream& out, const ReconstructArgs& args, bool streaming) {
    out << "{\n  \"command\": \"reconstruct\",\n  \"path\": " << (streaming ? "\"streaming\"" : "\"in-memory\"")
        << ",\n  \"input\": " << json_string(args.inputs.front()) << ",\n  \"inputs\": [";
    for (std::size_t i = 0; i < args.inputs.size(); ++i) out << (i ? ", " : "") << json_string(args.inputs[i]);
    out << "],\n  \"options\": {";
    const auto& table = reconstruct_options();
    for (std::size_t i = 0; i < table.size(); ++i)
        out << (i ? ", " : "") << json_string(table[i].name.substr(2)) << ": " << json_string(table[i].show(args));
    out << "},\n  \"counts\": {";
}

// The counts object's members.
void report_counts(std::ostringstream& out, const std::vector<std::pair<const char*, std::size_t>>& rows) {
    for (std::size_t i = 0; i < rows.size(); ++i)
        out << (i ? ", " : "") << "\n    " << json_string(rows[i].first) << ": " << rows[i].second;
}

// The seconds object and the closing brace.
void report_seconds(std::ostringstream& out, const std::vector<StageTime>& stages, double total) {
    out << "\n  },\n  \"seconds\": {";
    for (std::size_t i = 0; i < stages.size(); ++i)
        out << (i ? ", " : "") << "\n    " << json_string(stages[i].name) << ": " << stages[i].seconds;
    out << (stages.empty() ? "" : ",") << "\n    \"total\": " << total << "\n  }\n}\n";
}

// Sum of stage times.
double sum_of(const std::vector<StageTime>& stages) {
    double total = 0.0;
    for (const StageTime& t : stages) total += t.seconds;
    return total;
}

}  // namespace

std::string stream_report_json(const ReconstructArgs& args, const StreamStats& stats) {
    std::ostringstream out;
    out.precision(6);
    report_head(out, args, true);
    report_counts(out, stream_counts(stats));
    report_seconds(out, stats.stages, sum_of(stats.stages));
    return out.str();
}

std::string stream_summary_text(const ReconstructArgs& args, const StreamStats& stats) {
    std::ostringstream out;
    out.precision(3);
    out << "peel: streaming: " << stats.points << " points (" << stats.duplicates << " duplicates), "
        << stats.output_edges << " output edges";
    if (stats.closed_curves + stats.open_curves + stats.isolated_points > 0)
        out << ", " << stats.closed_curves << " closed curves (" << stats.holes << " holes), " << stats.open_curves
            << " open, " << stats.isolated_points << " isolated points";
    if (stats.fell_back) out << " (degenerate input: ran in memory on the global path)";
    out << "\npeel: " << stats.blocks << " blocks, " << stats.windows << " windows (" << stats.regrown
        << " regrown), largest " << stats.largest_window << " points, " << stats.spill_bytes / (1 << 20)
        << " MiB spilled\npeel: " << std::fixed << sum_of(stats.stages) << " s;";
    for (const StageTime& t : stats.stages) out << " " << t.name << " " << t.seconds;
    out << "\npeel: wrote " << output_name(args.output) << "\n";
    return out.str();
}

std::string report_json(const ReconstructArgs& args, const Stats& stats) {
    std::ostringstream out;
    out.precision(6);
    report_head(out, args, false);
    report_counts(out, counts(stats));
    out << "\n  },\n  \"noise_and_crossings\": {";
    const auto facts = stage_facts(stats);
    for (std::size_t i = 0; i < facts.size(); ++i)
        out << (i ? ", " : "") << "\n    " << json_string(facts[i].first) << ": " << facts[i].second;
    report_seconds(out, stats.stages, sum_of(stats.stages));
    return out.str();
}

std::string noise_text(const Stats& stats) {
    std::ostringstream out;
    out.precision(3);
    const auto percent_of_dense = [&](std::size_t n) {
        return stats.noise.dense_vertices ? 100.0 * double(n) / double(stats.noise.dense_vertices) : 0.0;
    };
    out << "peel: noise: " << stats.noise.flower_vertices << " flower vertices ("
        << percent_of_dense(stats.noise.dense_flower_vertices) << " % of the dense ones), "
        << percent_of_dense(stats.noise.dense_same_side_vertices) << " % with their nearest two on one side, "
        << (stats.noise.detected ? "noise detected" : "no noise detected");
    if (stats.mu.distance > 0.0)
        out << "; mu " << stats.mu.distance << ": " << stats.mu.centres << " centres, " << stats.mu.simplified_away
            << " points simplified away";
    if (stats.mu.uncovered > 0) out << ", " << stats.mu.uncovered << " uncovered kept";
    if (stats.mu.net_centres > 0) out << " (" << stats.mu.net_centres << " of the centres from the net)";
    if (!stats.mu.choice.empty()) out << "; mu auto: " << stats.mu.choice;
    if (stats.mu.refined_vertices > 0)
        out << "; curves refined onto the band's middle (" << stats.mu.refined_vertices << " vertices)";
    out << "\n";
    if (stats.crossings.theta > 0.0 || stats.crossings.curve_ends > 0)
        out << "peel: crossings: theta " << stats.crossings.theta << ", " << stats.crossings.curve_ends
            << " curve ends, " << stats.crossings.added_edges << " edges added, " << stats.crossings.junctions
            << " junctions, " << stats.crossings.loose_ends << " loose ends, " << stats.crossings.faces
            << " faces through junctions\n";
    return out.str();
}

std::string summary_text(const ReconstructArgs& args, const Stats& stats) {
    std::ostringstream out;
    out.precision(3);
    out << "peel: " << stats.input.points << " points (" << stats.input.duplicates << " duplicates), "
        << stats.edges.delaunay << " Delaunay edges, " << stats.edges.step1 << " after step 1, " << stats.edges.output
        << " output edges\n"
        << "peel: " << stats.curves.closed << " closed curves (" << stats.curves.holes << " holes), "
        << stats.curves.open << " open curves, " << stats.curves.isolated_points << " isolated points"
        << (stats.filtered.dropped_curves ? ", " + std::to_string(stats.filtered.dropped_curves) + " chains dropped"
                                          : std::string())
        << (stats.filtered.jump_edges ? ", " + std::to_string(stats.filtered.jump_edges) + " jumps dropped"
                                      : std::string())
        << outlier_text(stats.outliers) << "\n"
        << noise_text(stats) << "peel: "
        << (stats.tiling.tiles ? std::to_string(stats.tiling.tiles) + " tiles, " : std::string("global path, "))
        << std::fixed << sum_of(stats.stages) << " s;";
    for (const StageTime& t : stats.stages) out << " " << t.name << " " << t.seconds;
    out << "\npeel: wrote " << output_name(args.output) << "\n";
    return out.str();
}

}  // namespace peel::cli
