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
        throw UsageError(std::string(name), std::string(text),
                         std::string(name) + ": expected a non-negative integer, got \"" + std::string(text) + "\"");
    return value;
}

// Parses a finite floating-point option value.
double parse_double(std::string_view name, std::string_view text) {
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        throw UsageError(std::string(name), std::string(text),
                         std::string(name) + ": expected a number, got \"" + std::string(text) + "\"");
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
        if (!spec) throw UsageError(std::string(arg), "unknown option " + std::string(arg));
        if (spec->value_name.empty()) {
            if (has_inline) throw UsageError(std::string(arg), std::string(arg) + " takes no value");
            spec->set(args, "");
        } else if (has_inline) {
            spec->set(args, inline_value);
        } else {
            if (i + 1 >= argv.size())
                throw UsageError(std::string(arg),
                                 std::string(arg) + " needs a value (" + std::string(spec->value_name) + ")");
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

// Shows a flag's member.
std::string show_bool(bool on) { return on ? "true" : "false"; }

// An option reading an unsigned integer into the member `field` picks
// (field: a generic lambda returning a reference to it).
template <class A, class Field>
OptionSpec<A> unsigned_option(std::string_view name, std::string_view short_name, std::string_view value_name,
                              std::string help, Field field, Scope scope = Scope::run) {
    return {name, short_name, value_name, std::move(help),
            [name, field](A& a, std::string_view v) {
                auto& member = field(a);
                member = parse_unsigned<std::remove_reference_t<decltype(member)>>(name, v);
            },
            [field](const A& a) { return std::to_string(field(a)); }, scope};
}

// An option reading a text into the member `field` picks.
template <class A, class Field>
OptionSpec<A> text_option(std::string_view name, std::string_view short_name, std::string_view value_name,
                          std::string help, Field field, Scope scope = Scope::run) {
    return {name, short_name, value_name, std::move(help), [field](A& a, std::string_view v) { field(a) = v; },
            [field](const A& a) { return std::string(field(a)); }, scope};
}

// An option reading a finite number into the member `field` picks.
template <class A, class Field>
OptionSpec<A> double_option(std::string_view name, std::string_view value_name, std::string help, Field field) {
    return {name, "", value_name, std::move(help), [name, field](A& a, std::string_view v) { field(a) = parse_double(name, v); },
            [field](const A& a) { return show_double(field(a)); }};
}

// A flag setting the member `field` picks to `to`; shown as that member.
template <class A, class Field>
OptionSpec<A> flag_option(std::string_view name, std::string_view short_name, std::string help, Field field,
                          Scope scope = Scope::run, bool to = true) {
    return {name, short_name, "", std::move(help), [field, to](A& a, std::string_view) { field(a) = to; },
            [field](const A& a) { return show_bool(field(a)); }, scope};
}

// Options::path and tile_count as --tiles reads them.
std::string show_tiles(const Options& options) {
    switch (options.path) {
    case Options::Path::automatic: return "0";
    case Options::Path::global: return "1";
    case Options::Path::tiled: break;
    }
    return std::to_string(options.tile_count);
}

// The options several commands share, each declared once here; A has an `engine` (Options).
// --tiles: Options::path and tile_count (set_tiles).
template <class A>
OptionSpec<A> tiles_option() {
    return {"--tiles", "", "N", "1: one global triangulation (the exact oracle); 0: tiles of --tile-points; N: about N tiles",
            [](A& a, std::string_view v) { set_tiles(a.engine, parse_unsigned<unsigned>("--tiles", v)); },
            [](const A& a) { return show_tiles(a.engine); }, Scope::engine};
}

// --threads.
template <class A>
OptionSpec<A> threads_option() {
    return unsigned_option<A>("--threads", "", "N", "worker threads; 0 = all cores",
                              [](auto& a) -> auto& { return a.engine.threads; }, Scope::engine);
}

// --tile-points (at least 1).
template <class A>
OptionSpec<A> tile_points_option() {
    return {"--tile-points", "", "N", "target points per tile of the tiled path",
            [](A& a, std::string_view v) {
                a.engine.tile_points = parse_unsigned<std::size_t>("--tile-points", v);
                if (a.engine.tile_points == 0)
                    throw UsageError("--tile-points", "0", "--tile-points: must be at least 1");
            },
            [](const A& a) { return std::to_string(a.engine.tile_points); }, Scope::engine};
}

// --mu.
template <class A>
OptionSpec<A> mu_option() {
    return {"--mu", "", "X|Nx|auto",
            "simplify noise: discs of radius X around flower centres; Nx: N times the median spacing; "
            "auto: chosen from the data",
            [](A& a, std::string_view v) { a.engine.mu = parse_stage_parameter("--mu", v, true); },
            [](const A& a) { return show_stage_parameter(a.engine.mu); }, Scope::engine};
}

// --keep-uncovered.
template <class A>
OptionSpec<A> keep_uncovered_option() {
    return flag_option<A>(
        "--keep-uncovered", "",
        "with --mu: keep the points within mu of no centre beside the centres, as the paper's text does "
        "(default: the centres alone, as the authors' code; the leftovers break noisy curves into fragments)",
        [](auto& a) -> auto& { return a.engine.keep_uncovered; }, Scope::engine);
}

// --net.
template <class A>
OptionSpec<A> net_option() {
    return flag_option<A>(
        "--net", "",
        "with --mu X: complete the centres to a mu-net, the points within mu of no centre taken as candidates "
        "too, after the flower vertices (beyond the paper; --mu auto always does, so --mu Nx --net repeats "
        "its choice)",
        [](auto& a) -> auto& { return a.engine.net; }, Scope::engine);
}

// --quiet, with the command's help.
template <class A>
OptionSpec<A> quiet_option(std::string help) {
    return flag_option<A>("--quiet", "-q", std::move(help), [](auto& a) -> auto& { return a.quiet; });
}

// --progress, with the command's help.
template <class A>
OptionSpec<A> progress_option(std::string help) {
    return flag_option<A>("--progress", "", std::move(help), [](auto& a) -> auto& { return a.progress; });
}

// --report, with the command's help.
template <class A>
OptionSpec<A> report_option(std::string help) {
    return text_option<A>("--report", "", "FILE", std::move(help), [](auto& a) -> auto& { return a.report; });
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
        throw UsageError(std::string(name), std::string(text),
                         std::string(name) + ": expected a non-negative number" + (spacing_allowed ? ", Nx" : "") +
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

std::vector<std::string> format_names(bool gis) {
    std::vector<std::string> names;
    for (const io::Format format : io::formats()) {
        if (io::is_gis_format(format) != gis) continue;
        names.emplace_back(format == io::Format::ogr ? std::string_view("ogr:DRIVER") : io::format_name(format));
    }
    return names;
}

std::string join_words(const std::vector<std::string>& words, std::string_view last_join) {
    std::string out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i > 0) out += i + 1 == words.size() ? last_join : std::string_view(", ");
        out += words[i];
    }
    return out;
}

// The --drop-chains help, with the filter's limits from the engine.
std::string drop_chains_help() {
    return "drop curves of fewer than " + std::to_string(kChainMinVertices) + " vertices or a mean turning angle "
           "above " + show_double(kChainMaxMeanTurn) + " rad (outlier chains), then take spurs and long tails (curve "
           "ends that a smoother curve replaces) and detours (zig-zags the curve bypasses without them) out as "
           "outliers and reconstruct again";
}

// The --drop-chains option: the filter on every input (also after --auto, which filters only where it detects outlier chains).
OptionSpec<ReconstructArgs> drop_chains_option() {
    using A = ReconstructArgs;
    return {"--drop-chains", "", "", drop_chains_help(),
            [](A& a, std::string_view) {
                a.engine.drop_chains = true;
                a.engine.drop_chains_when_outliers = false;
            },
            [](const A& a) { return show_bool(a.engine.drop_chains && !a.engine.drop_chains_when_outliers); },
            Scope::engine};
}

// The --size option (.png pictures).
OptionSpec<ReconstructArgs> size_option() {
    using A = ReconstructArgs;
    return {"--size", "", "WxH|W", "size of a .png picture in pixels (16 to 32768 a side, 2^28 in all); W alone: "
            "that wide, as tall as the data's aspect asks (a quarter to twice the width)",
            [](A& a, std::string_view v) {
                try {
                    std::tie(a.width, a.height) = io::parse_picture_size(v);
                } catch (const InvalidOption& e) {
                    throw UsageError(e.name(), e.value(), e.what());
                }
            },
            [](const A& a) {
                const std::string w = std::to_string(a.width == 0 ? io::kPngDefaultWidth : a.width);
                return a.height == 0 ? w : w + "x" + std::to_string(a.height);
            },
            Scope::writing};
}

// The --auto option: every automatic mode.
OptionSpec<ReconstructArgs> auto_option() {
    using A = ReconstructArgs;
    using Mode = StageParameter::Mode;
    return {"--auto", "", "", "detect and apply what the input needs: --mu auto --theta auto, and --drop-chains "
            "where outlier chains are detected (the curves it would drop have a median edge at least " +
            show_double(kChainOutlierEdgeRatio) + " times the kept curves'); options after it override; where "
            "nothing is detected the output is the plain one",
            [](A& a, std::string_view) {
                a.engine.mu = StageParameter{Mode::automatic, 0.0};
                a.engine.theta = StageParameter{Mode::automatic, 0.0};
                a.engine.drop_chains = true;
                a.engine.drop_chains_when_outliers = true;
            },
            [](const A& a) {
                const Options& o = a.engine;
                return show_bool(o.mu.mode == Mode::automatic && o.theta.mode == Mode::automatic && o.drop_chains &&
                                 o.drop_chains_when_outliers);
            },
            Scope::engine};
}

// The --plain option: Algorithm 1 alone.
OptionSpec<ReconstructArgs> plain_option() {
    using A = ReconstructArgs;
    return {"--plain", "", "", "the paper's Algorithm 1 alone: no mu, theta, chain filter or jump ratio (clears "
            "the options before it)",
            [](A& a, std::string_view) {
                a.engine.mu = {};
                a.engine.theta = {};
                a.engine.drop_chains = false;
                a.engine.jump_ratio = 0.0;
            },
            [](const A& a) {
                const Options& o = a.engine;
                return show_bool(!o.mu.on() && !o.theta.on() && !o.drop_chains && o.jump_ratio == 0.0);
            },
            Scope::engine};
}

// The --jump-ratio option.
OptionSpec<ReconstructArgs> jump_ratio_option() {
    using A = ReconstructArgs;
    return {"--jump-ratio", "", "X", "drop every edge more than X (at least 1) times longer than every other edge at "
            "both its ends: a jump across a gap, which no sampled curve makes (noisy input; 6 is a good value; "
            "0: off)",
            [](A& a, std::string_view v) {
                a.engine.jump_ratio = parse_double("--jump-ratio", v);
                if (a.engine.jump_ratio != 0.0 && a.engine.jump_ratio < 1.0)
                    throw UsageError("--jump-ratio", std::string(v),
                                     "--jump-ratio: expected 0 or a number of at least 1, got \"" + std::string(v) +
                                         "\"");
            },
            [](const A& a) { return a.engine.jump_ratio > 0.0 ? show_double(a.engine.jump_ratio) : std::string("off"); },
            Scope::engine};
}

const std::vector<OptionSpec<ReconstructArgs>>& reconstruct_options() {
    using A = ReconstructArgs;
    static const std::vector<OptionSpec<A>> table = {
        text_option<A>("--output", "-o", "OUTPUT", "output file; its extension picks the format",
                       [](auto& a) -> auto& { return a.output; }),
        text_option<A>("--format", "", "F",
                       "output format: " + join_words(format_names(false), ", ") + "; through GDAL: " +
                           join_words(format_names(true), ", or ") +
                           " for any OGR vector driver (overrides the extension)",
                       [](auto& a) -> auto& { return a.format; }, Scope::writing),
        text_option<A>("--crs", "", "CRS",
                       "coordinate reference system of the points, as GDAL reads it (EPSG:25832, WKT, "
                       "PROJJSON); written into .gpkg, .shp, .fgb and OGR outputs, and into .geojson only when given "
                       "(RFC 7946 assumes WGS 84)",
                       [](auto& a) -> auto& { return a.crs; }, Scope::writing),
        size_option(),
        {"--svg-points", "", "all|sample|none", "input points an .svg draws: all; sample: at most 20000 (every "
         "k-th), isolated points as crosses up to 500 of them, as small dots beyond; none: no input points",
         [](A& a, std::string_view v) {
             if (v != "all" && v != "sample" && v != "none")
                 throw UsageError("--svg-points", std::string(v),
                                  "--svg-points: expected all, sample or none, got \"" + std::string(v) + "\"");
             a.svg_points = v;
         },
         [](const A& a) { return a.svg_points.empty() ? std::string("sample") : a.svg_points; }, Scope::writing},
        tiles_option<A>(),
        threads_option<A>(),
        tile_points_option<A>(),
        mu_option<A>(),
        keep_uncovered_option<A>(),
        net_option<A>(),
        flag_option<A>("--no-refine", "",
                       "with --mu: write the polygon through the centres, not the curve moved onto the middle of the "
                       "noisy band (the curve formats show the refined curve by default; .edges, .obj and .ply "
                       "always hold the coarse edges between input ids)",
                       [](auto& a) -> auto& { return a.engine.refine; }, Scope::engine, false),
        {"--theta", "", "Y|auto",
         "restore self-intersections: a curve end joins its nearest Delaunay neighbour closer than Y times its "
         "edge; auto: chosen from facing curve ends",
         [](A& a, std::string_view v) { a.engine.theta = parse_stage_parameter("--theta", v, false); },
         [](const A& a) { return show_stage_parameter(a.engine.theta); }, Scope::engine},
        drop_chains_option(),
        auto_option(),
        plain_option(),
        jump_ratio_option(),
        report_option<A>("write a JSON run report (counts and time per stage)"),
        quiet_option<A>("no summary on stderr (and no progress line unless --progress)"),
        progress_option<A>("show the progress line on stderr (default: only when stderr is a terminal)"),
        flag_option<A>("--stream", "",
                       "take the out-of-core streaming path (any output but .svg, Steps 1-2 only) even when the "
                       "input fits in --memory; it starts by itself when the input would not fit",
                       [](auto& a) -> auto& { return a.stream; }),
        unsigned_option<A>("--memory", "", "MB",
                           "memory budget in MiB; inputs needing more stream through spill files "
                           "(0 = 80 % of the physical memory)",
                           [](auto& a) -> auto& { return a.memory_mb; }),
        text_option<A>("--tmp", "", "DIR", "folder for the streaming path's spill files (default: $TMPDIR or /tmp)",
                       [](auto& a) -> auto& { return a.tmp; }, Scope::writing),
        unsigned_option<A>("--block-points", "", "N", "points per block of the streaming path (0 = from --memory)",
                           [](auto& a) -> auto& { return a.block_points; }),
    };
    return table;
}

const std::vector<OptionSpec<SimplifyArgs>>& simplify_options() {
    using A = SimplifyArgs;
    static const std::vector<OptionSpec<A>> table = {
        text_option<A>("--output", "-o", "OUTPUT", "output file: \"x y id role\" lines (role: centre or kept)",
                       [](auto& a) -> auto& { return a.output; }),
        mu_option<A>(),
        keep_uncovered_option<A>(),
        net_option<A>(),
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
        text_option<A>("--output", "-o", "PREFIX", "write PREFIX.xy (points) and PREFIX.edges (ground truth)",
                       [](auto& a) -> auto& { return a.prefix; }),
        unsigned_option<A>("--points", "-n", "N", "total number of points, outliers included",
                           [](auto& a) -> auto& { return a.points; }),
        unsigned_option<A>("--seed", "", "S", "random seed (same seed, same scene)", [](auto& a) -> auto& { return a.seed; }),
        double_option<A>("--noise", "X", "half-width of a noise band around the curves, in sample spacings",
                         [](auto& a) -> auto& { return a.noise; }),
        double_option<A>("--outliers", "F", "fraction of points scattered uniformly (0 <= F < 1)",
                         [](auto& a) -> auto& { return a.outliers; }),
        flag_option<A>("--npy", "", "write the points as PREFIX.npy (float64, shape (N, 2)) instead of PREFIX.xy",
                       [](auto& a) -> auto& { return a.npy; }),
        flag_option<A>("--no-truth", "", "do not write PREFIX.edges", [](auto& a) -> auto& { return a.no_truth; }),
        quiet_option<A>("print nothing on success"),
    };
    return table;
}

const std::vector<OptionSpec<EvaluateArgs>>& evaluate_options() {
    using A = EvaluateArgs;
    static const std::vector<OptionSpec<A>> table = {
        text_option<A>("--points", "-p", "FILE", "the input point file both edge lists refer to (required)",
                       [](auto& a) -> auto& { return a.points; }),
        text_option<A>("--truth", "-t", "FILE", "the ground-truth edge list, \"i j\" per line (required)",
                       [](auto& a) -> auto& { return a.truth; }),
        text_option<A>("--clean", "-c", "FILE",
                       "the noise-free position of every point (peel generate --noise writes PREFIX.clean.xy): the "
                       "truth is measured there",
                       [](auto& a) -> auto& { return a.clean; }),
        flag_option<A>("--json", "", "print the metrics as JSON", [](auto& a) -> auto& { return a.json; }),
    };
    return table;
}

const std::vector<OptionSpec<BatchArgs>>& batch_options() {
    using B = BatchArgs;
    static const std::vector<OptionSpec<B>> table = [] {
        std::vector<OptionSpec<B>> t = {
            text_option<B>("--out-dir", "", "DIR",
                           "folder of the outputs, DIR/<input name without extension>.<format> (made if missing)",
                           [](auto& b) -> auto& { return b.out_dir; }),
            unsigned_option<B>("--jobs", "-j", "N",
                               "inputs reconstructed at once (0: as many as the cores, each on cores / N threads)",
                               [](auto& b) -> auto& { return b.jobs; }),
            flag_option<B>("--skip-existing", "", "leave inputs whose output exists alone (resumes a batch)",
                           [](auto& b) -> auto& { return b.skip_existing; }),
            report_option<B>("write a JSON report: every input's status, message, counts and seconds"),
            quiet_option<B>("no summary on stderr (failures are still named)"),
            progress_option<B>("show the batch's progress line (default: only when stderr is a terminal)"),
        };
        // One input's reconstruct options (how it is written and reconstructed), declared once in reconstruct_options().
        for (const OptionSpec<ReconstructArgs>& s : reconstruct_options()) {
            if (s.scope == Scope::run) continue;
            t.push_back({s.name, s.short_name, s.value_name, s.help,
                         [set = s.set](B& b, std::string_view v) { set(b.job, v); },
                         [show = s.show](const B& b) { return show(b.job); }, s.scope});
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
    if (!args.engine.mu.on()) throw UsageError("simplify needs --mu X, --mu Nx or --mu auto");
    return args;
}

std::string simplify_help() {
    return "usage: peel simplify INPUT -o OUTPUT --mu X|Nx|auto [options]\n\n"
           "Finds the flower vertices of INPUT (noise), selects centres greedily at least\n"
           "mu apart, and writes the retained points: the centres (with --keep-uncovered also\n"
           "every point within mu of no centre), as \"x y id role\" lines with the original ids.\n\n" +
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

namespace {

// The extensions of the formats peel writes itself, as the usage text lists them.
std::string output_extensions() {
    std::vector<std::string> extensions = format_names(false);
    for (std::string& name : extensions) name.insert(0, ".");
    return join_words(extensions, " or ");
}

}  // namespace

std::string reconstruct_help() {
    return "usage: peel reconstruct INPUT [INPUT ...] -o OUTPUT [options]\n\n"
           "Reconstructs curves from the points in the INPUT files (text: x y per line, .ply,\n"
           ".las, .npy; picked per file by its first bytes, then its extension) and writes\n"
           "them to OUTPUT (" + output_extensions() + ").\n"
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
