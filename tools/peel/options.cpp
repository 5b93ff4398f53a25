// The option tables and the one generic parser behind them.
#include "options.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace peel::cli {
namespace {

// Parses an unsigned integer option value.
template <class T>
T parse_unsigned(std::string_view name, std::string_view text) {
    T value{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
        throw UsageError(std::string(name) + ": expected a non-negative integer, got \"" + std::string(text) + "\"");
    return value;
}

// Parses a finite floating-point option value.
double parse_double(std::string_view name, std::string_view text) {
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        throw UsageError(std::string(name) + ": expected a number, got \"" + std::string(text) + "\"");
    return value;
}

// Shows a double the way a user would type it.
std::string show_double(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

// Finds the table entry for an option spelling.
template <class Args>
const OptionSpec<Args>* find_option(const std::vector<OptionSpec<Args>>& table, std::string_view arg) {
    for (const auto& spec : table)
        if (arg == spec.name || (!spec.short_name.empty() && arg == spec.short_name)) return &spec;
    return nullptr;
}

// Splits argv into options (from the table) and positional arguments.
template <class Args>
std::vector<std::string_view> parse_options(const std::vector<OptionSpec<Args>>& table,
                                            const std::vector<std::string_view>& argv, Args& args) {
    std::vector<std::string_view> positional;
    for (std::size_t i = 0; i < argv.size(); ++i) {
        std::string_view arg = argv[i];
        std::string_view inline_value;
        bool has_inline = false;
        if (arg.starts_with("--") && arg.find('=') != std::string_view::npos) {
            inline_value = arg.substr(arg.find('=') + 1);
            arg = arg.substr(0, arg.find('='));
            has_inline = true;
        }
        if (arg.size() < 2 || arg[0] != '-' || (arg[1] >= '0' && arg[1] <= '9')) {
            positional.push_back(argv[i]);
            continue;
        }
        const OptionSpec<Args>* spec = find_option(table, arg);
        if (!spec) throw UsageError("unknown option " + std::string(arg));
        if (spec->value_name.empty()) {
            if (has_inline) throw UsageError(std::string(arg) + " takes no value");
            spec->set(args, "");
        } else if (has_inline) {
            spec->set(args, inline_value);
        } else {
            if (i + 1 >= argv.size()) throw UsageError(std::string(arg) + " needs a value (" + std::string(spec->value_name) + ")");
            spec->set(args, argv[++i]);
        }
    }
    return positional;
}

// Formats a table as the options part of a help text.
template <class Args>
std::string options_help(const std::vector<OptionSpec<Args>>& table) {
    const Args defaults{};
    std::ostringstream out;
    out << "options:\n";
    for (const auto& spec : table) {
        std::string left = "  ";
        if (!spec.short_name.empty()) left += std::string(spec.short_name) + ", ";
        left += std::string(spec.name);
        if (!spec.value_name.empty()) left += " " + std::string(spec.value_name);
        out << left << std::string(left.size() < 26 ? 26 - left.size() : 1, ' ') << spec.help;
        const std::string shown = spec.show(defaults);
        if (!spec.value_name.empty() && !shown.empty()) out << " (default: " << shown << ")";
        out << "\n";
    }
    return out.str();
}

}  // namespace

const std::vector<OptionSpec<ReconstructArgs>>& reconstruct_options() {
    using A = ReconstructArgs;
    static const std::vector<OptionSpec<A>> table = {
        {"--output", "-o", "OUTPUT", "output file; its extension picks the format",
         [](A& a, std::string_view v) { a.output = v; }, [](const A& a) { return a.output; }},
        {"--format", "", "F", "output format: edges, geojson, geojsonl, wkt, csv, svg, obj, ply (overrides the extension)",
         [](A& a, std::string_view v) { a.format = v; }, [](const A& a) { return a.format; }},
        {"--tiles", "", "N", "1: one global triangulation (the exact oracle); 0: tiles of --tile-points; N: about N tiles",
         [](A& a, std::string_view v) { a.tiles = parse_unsigned<unsigned>("--tiles", v); },
         [](const A& a) { return std::to_string(a.tiles); }},
        {"--threads", "", "N", "worker threads; 0 = all cores",
         [](A& a, std::string_view v) { a.threads = parse_unsigned<unsigned>("--threads", v); },
         [](const A& a) { return std::to_string(a.threads); }},
        {"--tile-points", "", "N", "target points per tile of the tiled path",
         [](A& a, std::string_view v) {
             a.tile_points = parse_unsigned<std::size_t>("--tile-points", v);
             if (a.tile_points == 0) throw UsageError("--tile-points: must be at least 1");
         },
         [](const A& a) { return std::to_string(a.tile_points); }},
        {"--report", "", "FILE", "write a JSON run report (counts and time per stage)",
         [](A& a, std::string_view v) { a.report = v; }, [](const A& a) { return a.report; }},
        {"--quiet", "-q", "", "no summary on stderr (and no progress line unless --progress)",
         [](A& a, std::string_view) { a.quiet = true; }, [](const A& a) { return a.quiet ? "true" : "false"; }},
        {"--progress", "", "", "show the progress line on stderr (default: only when stderr is a terminal)",
         [](A& a, std::string_view) { a.progress = true; },
         [](const A& a) { return a.progress ? "true" : "false"; }},
    };
    return table;
}

const std::vector<OptionSpec<GenerateArgs>>& generate_options() {
    using A = GenerateArgs;
    static const std::vector<OptionSpec<A>> table = {
        {"--output", "-o", "PREFIX", "write PREFIX.xy (points) and PREFIX.edges (ground truth)",
         [](A& a, std::string_view v) { a.prefix = v; }, [](const A& a) { return a.prefix; }},
        {"--points", "-n", "N", "total number of points, outliers included",
         [](A& a, std::string_view v) { a.points = parse_unsigned<std::size_t>("--points", v); },
         [](const A& a) { return std::to_string(a.points); }},
        {"--seed", "", "S", "random seed (same seed, same scene)",
         [](A& a, std::string_view v) { a.seed = parse_unsigned<std::uint64_t>("--seed", v); },
         [](const A& a) { return std::to_string(a.seed); }},
        {"--noise", "", "X", "half-width of a noise band around the curves, in sample spacings",
         [](A& a, std::string_view v) { a.noise = parse_double("--noise", v); },
         [](const A& a) { return show_double(a.noise); }},
        {"--outliers", "", "F", "fraction of points scattered uniformly (0 <= F < 1)",
         [](A& a, std::string_view v) { a.outliers = parse_double("--outliers", v); },
         [](const A& a) { return show_double(a.outliers); }},
        {"--quiet", "-q", "", "print nothing on success",
         [](A& a, std::string_view) { a.quiet = true; }, [](const A& a) { return a.quiet ? "true" : "false"; }},
    };
    return table;
}

ReconstructArgs parse_reconstruct(const std::vector<std::string_view>& argv) {
    ReconstructArgs args;
    const auto positional = parse_options(reconstruct_options(), argv, args);
    if (positional.empty()) throw UsageError("reconstruct needs at least one INPUT file");
    args.inputs.assign(positional.begin(), positional.end());
    if (args.output.empty()) throw UsageError("reconstruct needs -o OUTPUT");
    return args;
}

GenerateArgs parse_generate(const std::vector<std::string_view>& argv) {
    GenerateArgs args;
    const auto positional = parse_options(generate_options(), argv, args);
    if (positional.size() != 1) throw UsageError("generate needs exactly one SCENE name");
    args.scene = positional[0];
    if (args.prefix.empty()) throw UsageError("generate needs -o PREFIX");
    return args;
}

std::string reconstruct_help() {
    return "usage: peel reconstruct INPUT [INPUT ...] -o OUTPUT [options]\n\n"
           "Reconstructs curves from the points in the INPUT files (text: x y per line, .ply,\n"
           ".las, .npy; picked per file by its first bytes, then its extension) and writes\n"
           "them to OUTPUT (.edges, .geojson, .geojsonl, .wkt, .csv, .svg, .obj or .ply).\n"
           "Several inputs are read in order; point ids continue from one file to the next.\n\n" +
           options_help(reconstruct_options());
}

std::string generate_help() {
    return "usage: peel generate SCENE -o PREFIX [options]\n\n"
           "Writes a synthetic scene with ground truth: PREFIX.xy and PREFIX.edges.\n\n" +
           options_help(generate_options());
}

}  // namespace peel::cli
