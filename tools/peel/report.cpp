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
            {"certification_rounds", s.certification_rounds}};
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
    out << "\n  },\n  \"seconds\": {";
    for (std::size_t i = 0; i < stats.stages.size(); ++i)
        out << (i ? ", " : "") << "\n    " << quoted(stats.stages[i].name) << ": " << stats.stages[i].seconds;
    out << (stats.stages.empty() ? "" : ",") << "\n    \"total\": " << total_seconds(stats) << "\n  }\n}\n";
    return out.str();
}

std::string summary_text(const ReconstructArgs& args, const Stats& stats) {
    std::ostringstream out;
    out.precision(3);
    out << "peel: " << stats.points << " points (" << stats.duplicates << " duplicates), "
        << stats.delaunay_edges << " Delaunay edges, " << stats.step1_edges << " after step 1, "
        << stats.output_edges << " output edges\n"
        << "peel: " << stats.closed_curves << " closed curves (" << stats.holes << " holes), "
        << stats.open_curves << " open curves, " << stats.isolated_points << " isolated points\n"
        << "peel: " << (stats.tiles ? std::to_string(stats.tiles) + " tiles, " : std::string("global path, "))
        << std::fixed << total_seconds(stats) << " s;";
    for (const StageTime& t : stats.stages) out << " " << t.name << " " << t.seconds;
    out << "\npeel: wrote " << args.output << "\n";
    return out.str();
}

}  // namespace peel::cli
