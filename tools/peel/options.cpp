// The option tables and the one generic parser behind them.
#include "options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "peel/io/writers.hpp"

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
        if (!spec.short_name.empty()) left.append(spec.short_name).append(", ");
        left.append(spec.name);
        if (!spec.value_name.empty()) left.append(" ").append(spec.value_name);
        out << left << std::string(left.size() < 26 ? 26 - left.size() : 1, ' ') << spec.help;
        const std::string shown = spec.show(defaults);
        if (!spec.value_name.empty() && !shown.empty()) out << " (default: " << shown << ")";
        out << "\n";
    }
    return out.str();
}

// The options several commands share, each declared once here.
template <class A>
OptionSpec<A> tiles_option() {
    return {"--tiles", "", "N", "1: one global triangulation (the exact oracle); 0: tiles of --tile-points; N: about N tiles",
            [](A& a, std::string_view v) { a.tiles = parse_unsigned<unsigned>("--tiles", v); },
            [](const A& a) { return std::to_string(a.tiles); }};
}

template <class A>
OptionSpec<A> threads_option() {
    return {"--threads", "", "N", "worker threads; 0 = all cores",
            [](A& a, std::string_view v) { a.threads = parse_unsigned<unsigned>("--threads", v); },
            [](const A& a) { return std::to_string(a.threads); }};
}

template <class A>
OptionSpec<A> tile_points_option() {
    return {"--tile-points", "", "N", "target points per tile of the tiled path",
            [](A& a, std::string_view v) {
                a.tile_points = parse_unsigned<std::size_t>("--tile-points", v);
                if (a.tile_points == 0) throw UsageError("--tile-points: must be at least 1");
            },
            [](const A& a) { return std::to_string(a.tile_points); }};
}

template <class A>
OptionSpec<A> mu_option() {
    return {"--mu", "", "X|Nx|auto",
            "simplify noise: discs of radius X around flower centres; Nx: N times the median spacing; "
            "auto: chosen from the data",
            [](A& a, std::string_view v) { a.mu = parse_stage_parameter("--mu", v, true); },
            [](const A& a) { return show_stage_parameter(a.mu); }};
}

template <class A>
OptionSpec<A> keep_uncovered_option() {
    return {"--keep-uncovered", "", "",
            "with --mu: keep the points within mu of no centre beside the centres, as the paper's text does "
            "(default: the centres alone, as the authors' code; the leftovers break noisy curves into fragments)",
            [](A& a, std::string_view) { a.keep_uncovered = true; },
            [](const A& a) { return a.keep_uncovered ? "true" : "false"; }};
}

template <class A>
OptionSpec<A> quiet_option(std::string_view help) {
    return {"--quiet", "-q", "", help, [](A& a, std::string_view) { a.quiet = true; },
            [](const A& a) { return a.quiet ? "true" : "false"; }};
}

}  // namespace

StageParameter parse_stage_parameter(std::string_view name, std::string_view text, bool spacing_allowed) {
    using Mode = StageParameter::Mode;
    if (text == "auto") return {Mode::automatic, 0.0};
    if (text == "off" || text == "0") return {};
    const bool multiple = spacing_allowed && text.size() > 1 && (text.back() == 'x' || text.back() == 'X');
    const std::string_view number = multiple ? text.substr(0, text.size() - 1) : text;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (ec != std::errc() || end != number.data() + number.size() || !std::isfinite(value) || value < 0.0)
        throw UsageError(std::string(name) + ": expected a non-negative number" + (spacing_allowed ? ", Nx" : "") +
                         " or auto, got \"" + std::string(text) + "\"");
    if (value == 0.0) return {};
    return {multiple ? Mode::spacing_multiple : Mode::value, value};
}

std::string show_stage_parameter(const StageParameter& p) {
    switch (p.mode) {
    case StageParameter::Mode::off: return "off";
    case StageParameter::Mode::automatic: return "auto";
    case StageParameter::Mode::spacing_multiple: return show_double(p.value) + "x";
    case StageParameter::Mode::value: break;
    }
    return show_double(p.value);
}

Options engine_options(const ReconstructArgs& args) {
    Options options;
    options.tiles = args.tiles;
    options.threads = args.threads;
    options.tile_points = args.tile_points;
    options.mu = args.mu;
    options.keep_uncovered = args.keep_uncovered;
    options.refine = args.refine;
    options.theta = args.theta;
    options.drop_chains = args.drop_chains;
    options.drop_chains_when_outliers = args.drop_chains_when_outliers;
    options.jump_ratio = args.jump_ratio;
    return options;
}

const std::vector<OptionSpec<ReconstructArgs>>& reconstruct_options() {
    using A = ReconstructArgs;
    static const std::vector<OptionSpec<A>> table = {
        {"--output", "-o", "OUTPUT", "output file; its extension picks the format",
         [](A& a, std::string_view v) { a.output = v; }, [](const A& a) { return a.output; }},
        {"--format", "", "F", "output format: edges, geojson, geojsonl, wkt, csv, svg, png, obj, ply; through GDAL: "
         "gpkg, shp, fgb, or ogr:DRIVER for any OGR vector driver (overrides the extension)",
         [](A& a, std::string_view v) { a.format = v; }, [](const A& a) { return a.format; }},
        {"--crs", "", "CRS", "coordinate reference system of the points, as GDAL reads it (EPSG:25832, WKT, "
         "PROJJSON); written into .gpkg, .shp, .fgb and OGR outputs, and into .geojson only when given "
         "(RFC 7946 assumes WGS 84)",
         [](A& a, std::string_view v) { a.crs = v; }, [](const A& a) { return a.crs; }},
        {"--size", "", "WxH|W", "size of a .png picture in pixels (16 to 32768 a side, 2^28 in all); W alone: "
         "that wide, as tall as the data's aspect asks (a quarter to twice the width)",
         [](A& a, std::string_view v) {
             try {
                 std::tie(a.width, a.height) = io::parse_picture_size(v);
             } catch (const std::invalid_argument& e) {
                 throw UsageError(e.what());
             }
         },
         [](const A& a) {
             const std::string w = std::to_string(a.width == 0 ? io::kPngDefaultWidth : a.width);
             return a.height == 0 ? w : w + "x" + std::to_string(a.height);
         }},
        {"--svg-points", "", "all|sample|none", "input points an .svg draws: all; sample: at most 20000 (every "
         "k-th), isolated points as crosses up to 500 of them, as small dots beyond; none: no input points",
         [](A& a, std::string_view v) {
             if (v != "all" && v != "sample" && v != "none")
                 throw UsageError("--svg-points: expected all, sample or none, got \"" + std::string(v) + "\"");
             a.svg_points = v;
         },
         [](const A& a) { return a.svg_points.empty() ? std::string("sample") : a.svg_points; }},
        tiles_option<A>(),
        threads_option<A>(),
        tile_points_option<A>(),
        mu_option<A>(),
        keep_uncovered_option<A>(),
        {"--no-refine", "", "", "with --mu: write the polygon through the centres, not the curve moved onto the "
         "middle of the noisy band (the curve formats show the refined curve by default; .edges, .obj and .ply "
         "always hold the coarse edges between input ids)",
         [](A& a, std::string_view) { a.refine = false; }, [](const A& a) { return a.refine ? "true" : "false"; }},
        {"--theta", "", "Y|auto",
         "restore self-intersections: a curve end joins its nearest Delaunay neighbour closer than Y times its "
         "edge; auto: chosen from facing curve ends",
         [](A& a, std::string_view v) { a.theta = parse_stage_parameter("--theta", v, false); },
         [](const A& a) { return show_stage_parameter(a.theta); }},
        {"--drop-chains", "", "", "drop curves of fewer than 8 vertices or a mean turning angle above 0.5 rad "
         "(outlier chains), then take spurs and long tails (curve ends that a smoother curve replaces) and "
         "detours (zig-zags the curve bypasses without them) out as outliers and reconstruct again",
         [](A& a, std::string_view) {
             a.drop_chains = true;
             a.drop_chains_when_outliers = false;
         },
         [](const A& a) { return a.drop_chains ? "true" : "false"; }},
        {"--auto", "", "", "detect and apply what the input needs: --mu auto --theta auto --drop-chains "
         "(options after it override; where nothing is detected the output is the plain one only when "
         "no chain is dropped)",
         [](A& a, std::string_view) {
             a.mu = StageParameter{StageParameter::Mode::automatic, 0.0};
             a.theta = StageParameter{StageParameter::Mode::automatic, 0.0};
             a.drop_chains = true;
             a.drop_chains_when_outliers = true;
         },
         [](const A& a) {
             return a.mu.mode == StageParameter::Mode::automatic && a.theta.mode == StageParameter::Mode::automatic &&
                            a.drop_chains
                        ? "true"
                        : "false";
         }},
        {"--plain", "", "", "the paper's Algorithm 1 alone: no mu, theta, chain filter or jump ratio (clears "
         "the options before it)",
         [](A& a, std::string_view) {
             a.mu = {};
             a.theta = {};
             a.drop_chains = false;
             a.jump_ratio = 0.0;
         },
         [](const A& a) {
             return !a.mu.on() && !a.theta.on() && !a.drop_chains && a.jump_ratio == 0.0 ? "true" : "false";
         }},
        {"--jump-ratio", "", "X", "drop every edge more than X (at least 1) times longer than every other edge at "
         "both its ends: a jump across a gap, which no sampled curve makes (noisy input; 6 is a good value; "
         "0: off)",
         [](A& a, std::string_view v) {
             a.jump_ratio = parse_double("--jump-ratio", v);
             if (a.jump_ratio != 0.0 && a.jump_ratio < 1.0)
                 throw UsageError("--jump-ratio: expected 0 or a number of at least 1, got \"" + std::string(v) + "\"");
         },
         [](const A& a) { return a.jump_ratio > 0.0 ? show_double(a.jump_ratio) : std::string("off"); }},
        {"--report", "", "FILE", "write a JSON run report (counts and time per stage)",
         [](A& a, std::string_view v) { a.report = v; }, [](const A& a) { return a.report; }},
        {"--quiet", "-q", "", "no summary on stderr (and no progress line unless --progress)",
         [](A& a, std::string_view) { a.quiet = true; }, [](const A& a) { return a.quiet ? "true" : "false"; }},
        {"--progress", "", "", "show the progress line on stderr (default: only when stderr is a terminal)",
         [](A& a, std::string_view) { a.progress = true; },
         [](const A& a) { return a.progress ? "true" : "false"; }},
        {"--stream", "", "", "take the out-of-core streaming path (any output but .svg, Steps 1-2 only) "
         "even when the input fits in --memory; it starts by itself when the input would not fit",
         [](A& a, std::string_view) { a.stream = true; }, [](const A& a) { return a.stream ? "true" : "false"; }},
        {"--memory", "", "MB", "memory budget in MiB; inputs needing more stream through spill files "
         "(0 = 80 % of the physical memory)",
         [](A& a, std::string_view v) { a.memory_mb = parse_unsigned<std::size_t>("--memory", v); },
         [](const A& a) { return std::to_string(a.memory_mb); }},
        {"--tmp", "", "DIR", "folder for the streaming path's spill files (default: $TMPDIR or /tmp)",
         [](A& a, std::string_view v) { a.tmp = v; }, [](const A& a) { return a.tmp; }},
        {"--block-points", "", "N", "points per block of the streaming path (0 = from --memory)",
         [](A& a, std::string_view v) { a.block_points = parse_unsigned<std::size_t>("--block-points", v); },
         [](const A& a) { return std::to_string(a.block_points); }},
    };
    return table;
}

const std::vector<OptionSpec<SimplifyArgs>>& simplify_options() {
    using A = SimplifyArgs;
    static const std::vector<OptionSpec<A>> table = {
        {"--output", "-o", "OUTPUT", "output file: \"x y id role\" lines (role: centre or kept)",
         [](A& a, std::string_view v) { a.output = v; }, [](const A& a) { return a.output; }},
        mu_option<A>(),
        keep_uncovered_option<A>(),
        tiles_option<A>(),
        threads_option<A>(),
        tile_points_option<A>(),
        quiet_option<A>("no summary on stderr"),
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
        {"--npy", "", "", "write the points as PREFIX.npy (float64, shape (N, 2)) instead of PREFIX.xy",
         [](A& a, std::string_view) { a.npy = true; }, [](const A& a) { return a.npy ? "true" : "false"; }},
        {"--no-truth", "", "", "do not write PREFIX.edges",
         [](A& a, std::string_view) { a.no_truth = true; }, [](const A& a) { return a.no_truth ? "true" : "false"; }},
        {"--quiet", "-q", "", "print nothing on success",
         [](A& a, std::string_view) { a.quiet = true; }, [](const A& a) { return a.quiet ? "true" : "false"; }},
    };
    return table;
}

const std::vector<OptionSpec<EvaluateArgs>>& evaluate_options() {
    using A = EvaluateArgs;
    static const std::vector<OptionSpec<A>> table = {
        {"--points", "-p", "FILE", "the input point file both edge lists refer to (required)",
         [](A& a, std::string_view v) { a.points = v; }, [](const A& a) { return a.points; }},
        {"--truth", "-t", "FILE", "the ground-truth edge list, \"i j\" per line (required)",
         [](A& a, std::string_view v) { a.truth = v; }, [](const A& a) { return a.truth; }},
        {"--clean", "-c", "FILE", "the noise-free position of every point (peel generate --noise writes "
                                  "PREFIX.clean.xy): the truth is measured there",
         [](A& a, std::string_view v) { a.clean = v; }, [](const A& a) { return a.clean; }},
        {"--json", "", "", "print the metrics as JSON",
         [](A& a, std::string_view) { a.json = true; }, [](const A& a) { return a.json ? "true" : "false"; }},
    };
    return table;
}

const std::vector<OptionSpec<BatchArgs>>& batch_options() {
    using B = BatchArgs;
    static const std::vector<OptionSpec<B>> table = [] {
        std::vector<OptionSpec<B>> t = {
            {"--out-dir", "", "DIR", "folder of the outputs, DIR/<input name without extension>.<format> (made if missing)",
             [](B& b, std::string_view v) { b.out_dir = v; }, [](const B& b) { return b.out_dir; }},
            {"--jobs", "-j", "N", "inputs reconstructed at once (0: as many as the cores, each on cores / N threads)",
             [](B& b, std::string_view v) { b.jobs = parse_unsigned<unsigned>("--jobs", v); },
             [](const B& b) { return std::to_string(b.jobs); }},
            {"--skip-existing", "", "", "leave inputs whose output exists alone (resumes a batch)",
             [](B& b, std::string_view) { b.skip_existing = true; },
             [](const B& b) { return b.skip_existing ? "true" : "false"; }},
            {"--report", "", "FILE", "write a JSON report: every input's status, message, counts and seconds",
             [](B& b, std::string_view v) { b.report = v; }, [](const B& b) { return b.report; }},
            {"--quiet", "-q", "", "no summary on stderr (failures are still named)",
             [](B& b, std::string_view) { b.quiet = true; }, [](const B& b) { return b.quiet ? "true" : "false"; }},
            {"--progress", "", "", "show the batch's progress line (default: only when stderr is a terminal)",
             [](B& b, std::string_view) { b.progress = true; },
             [](const B& b) { return b.progress ? "true" : "false"; }},
        };
        // One input's reconstruct options, declared once in reconstruct_options().
        constexpr std::string_view kBatchOwn[] = {"--output", "--report", "--quiet", "--progress", "--stream",
                                                  "--memory", "--block-points"};
        for (const OptionSpec<ReconstructArgs>& s : reconstruct_options()) {
            if (std::find(std::begin(kBatchOwn), std::end(kBatchOwn), s.name) != std::end(kBatchOwn)) continue;
            t.push_back({s.name, s.short_name, s.value_name, s.help,
                         [set = s.set](B& b, std::string_view v) { set(b.job, v); },
                         [show = s.show](const B& b) { return show(b.job); }});
        }
        return t;
    }();
    return table;
}

BatchArgs parse_batch(const std::vector<std::string_view>& argv) {
    BatchArgs args;
    const auto positional = parse_options(batch_options(), argv, args);
    if (positional.empty()) throw UsageError("batch needs at least one INPUT file");
    args.job.inputs.assign(positional.begin(), positional.end());
    if (args.out_dir.empty()) throw UsageError("batch needs --out-dir DIR");
    if (args.job.format.empty()) throw UsageError("batch needs --format F (the outputs are named after the inputs)");
    return args;
}

std::string batch_help() {
    return "usage: peel batch INPUT... --out-dir DIR --format F [--jobs N] [--skip-existing] [reconstruct options]\n\n"
           "Reconstructs each INPUT on its own, as `peel reconstruct INPUT -o DIR/<name>.<F>` would, several at\n"
           "once, sharing the cores between the inputs and the engine's threads. A failing input is named and the\n"
           "others go on; the exit code is 1 when any failed.\n\noptions:\n" +
           options_help(batch_options());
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

SimplifyArgs parse_simplify(const std::vector<std::string_view>& argv) {
    SimplifyArgs args;
    const auto positional = parse_options(simplify_options(), argv, args);
    if (positional.size() != 1) throw UsageError("simplify needs exactly one INPUT file");
    args.input = positional[0];
    if (args.output.empty()) throw UsageError("simplify needs -o OUTPUT");
    if (!args.mu.on()) throw UsageError("simplify needs --mu X, --mu Nx or --mu auto");
    return args;
}

std::string simplify_help() {
    return "usage: peel simplify INPUT -o OUTPUT --mu X|Nx|auto [options]\n\n"
           "Finds the flower vertices of INPUT (noise), selects centres greedily at least\n"
           "mu apart, and writes the retained points: the centres and every point within\n"
           "mu of no centre, as \"x y id role\" lines with the original ids.\n\n" +
           options_help(simplify_options());
}

EvaluateArgs parse_evaluate(const std::vector<std::string_view>& argv) {
    EvaluateArgs args;
    const auto positional = parse_options(evaluate_options(), argv, args);
    if (positional.size() != 1) throw UsageError("evaluate needs exactly one RESULT edge file");
    args.result = positional[0];
    if (args.points.empty()) throw UsageError("evaluate needs --points FILE");
    if (args.truth.empty()) throw UsageError("evaluate needs --truth FILE");
    return args;
}

std::string reconstruct_help() {
    return "usage: peel reconstruct INPUT [INPUT ...] -o OUTPUT [options]\n\n"
           "Reconstructs curves from the points in the INPUT files (text: x y per line, .ply,\n"
           ".las, .npy; picked per file by its first bytes, then its extension) and writes\n"
           "them to OUTPUT (.edges, .geojson, .geojsonl, .wkt, .csv, .svg, .png, .obj or .ply).\n"
           "Several inputs are read in order; point ids continue from one file to the next.\n\n" +
           options_help(reconstruct_options());
}

std::string generate_help() {
    return "usage: peel generate SCENE -o PREFIX [options]\n\n"
           "Writes a synthetic scene with ground truth: PREFIX.xy and PREFIX.edges; with --noise also\n"
           "PREFIX.clean.xy, the noise-free position of every point (the truth edges join those:\n"
           "peel evaluate --clean PREFIX.clean.xy scores distances against the clean curves).\n\n" +
           options_help(generate_options());
}

std::string evaluate_help() {
    return "usage: peel evaluate --points P --truth T.edges RESULT.edges [--json]\n\n"
           "Scores the edges in RESULT against the ground truth T (both \"i j\" per line, ids\n"
           "into P): edge precision and recall (unordered pairs, repeats counted once,\n"
           "points with equal coordinates merged), two-sided Hausdorff and RMS distance\n"
           "between the curves, and closed/open curves, holes, junctions (degree >= 3)\n"
           "and crossing edge pairs of both. With --clean, the truth's distances and\n"
           "topology are taken on the noise-free points: the distance to the clean curves.\n\n" +
           options_help(evaluate_options());
}

}  // namespace peel::cli
