// peel: reconstruct curves from planar point clouds.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <functional>
#include <span>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "batch.hpp"
#include "evaluate.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "peel/generate/scenes.hpp"
#include "peel/io/atomic_file.hpp"
#include "peel/io/error.hpp"
#include "peel/io/gis.hpp"
#include "peel/io/point_stream.hpp"
#include "peel/io/read_points.hpp"
#include "peel/io/writers.hpp"
#include "peel/errors.hpp"
#include "peel/reconstruct.hpp"
#include "peel/stream.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace {

using namespace peel;

constexpr int kExitOk = 0;
constexpr int kExitIo = 1;
constexpr int kExitUsage = 2;

// Where each stage ends on the progress line: reading, the tiles, reconstructing, writing.
constexpr double kReadEnd = 0.2;
constexpr double kTilesEnd = 0.8;
constexpr double kReconstructEnd = 0.9;

constexpr const char* kMainHelp =
    "usage: peel COMMAND [options]\n\n"
    "commands:\n"
    "  reconstruct INPUT... -o OUTPUT  reconstruct curves from point files\n"
    "  batch INPUT... --out-dir DIR --format F\n"
    "                                  reconstruct each input on its own, several at once\n"
    "  simplify INPUT -o OUTPUT        keep the points the noise stage (--mu) retains\n"
    "  generate SCENE -o PREFIX        write a synthetic scene with ground truth\n"
    "  evaluate --points P --truth T RESULT\n"
    "                                  score RESULT edges against ground truth T\n"
    "  help [COMMAND]                  show help\n"
    "  --version                       show the version\n\n"
    "exit codes: 0 success, 1 input/output error, 2 usage error\n";

// Seconds since t0.
double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Refuses outputs that are one of the inputs (same device and inode, links
// followed) or one another, before anything is read or written.
void refuse_clobbering(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
    if (std::count(outputs.begin(), outputs.end(), "-") > 1)
        throw cli::UsageError("only one output can be standard output (-)");
    for (std::size_t k = 0; k < outputs.size(); ++k) {
        for (std::size_t j = 0; j < k; ++j)
            if (io::same_output(outputs[j], outputs[k]))
                throw cli::UsageError("the outputs " + outputs[j] + " and " + outputs[k] + " are one file");
        const auto output = io::output_file_id(outputs[k]);
        if (!output) continue;
        for (const std::string& input : inputs)
            if (io::input_file_id(input) == output)
                throw cli::UsageError("the output " + outputs[k] + " is the input " + input +
                                      "; writing it would destroy the points before they are read");
    }
}

// Sets standard input aside when it is one of the inputs ("-"), which then read under its name.
std::vector<std::string> take_standard_input(std::vector<std::string> inputs, const std::string& scratch_dir) {
    if (std::count(inputs.begin(), inputs.end(), "-") > 1) throw cli::UsageError("standard input (-) can be read once");
    for (std::string& input : inputs) {
        if (input != "-") continue;
        io::set_aside_standard_input(scratch_dir);
        input = std::string(io::kStandardInputName);
    }
    return inputs;
}

// The outputs checked before anything is read: writable, no input among them.
void check_outputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
    refuse_clobbering(inputs, outputs);
    for (const std::string& output : outputs) io::check_output(output);
}

// True when the run takes the streaming path: asked for, or the input would not fit the budget.
bool use_streaming(const cli::ReconstructArgs& args, io::Format format) {
    const std::string blocker = cli::streaming_blocker(args, format);
    if (args.stream) {
        if (!blocker.empty()) throw cli::UsageError("--stream", "--stream: " + blocker);
        return true;
    }
    const std::uint64_t points = io::PointStream(args.inputs).estimated_points();
    const double need_mb = double(points) * double(kInMemoryBytesPerPoint) / double(1 << 20);
    const std::size_t budget = cli::memory_budget_mb(args);
    if (need_mb <= double(budget)) return false;
    if (blocker.empty()) return true;
    if (!args.quiet)
        std::cerr << "peel: the input needs about " << std::size_t(need_mb) << " MiB in memory, over the budget of "
                  << budget << " MiB, but " << blocker << ": running in memory\n";
    return false;
}

// Ends a streaming run: the progress line, the report and the summary.
int finish_streaming(const cli::ReconstructArgs& args, const StreamStats& stats, cli::ProgressLine& progress) {
    progress.finish();
    if (!args.report.empty()) cli::write_text_file(args.report, cli::stream_report_json(args, stats));
    if (!args.quiet) std::cerr << cli::stream_summary_text(args, stats);
    return kExitOk;
}

// `peel reconstruct` on the streaming path: the points (.obj, .ply) as the first pass
// reads them, the edges as the merge of the blocks' runs yields them; or the
// curve formats from the curves once they are all assembled and nested.
int run_streaming(const cli::ReconstructArgs& args, io::Format format, const io::WriteOptions& writing,
                  cli::ProgressLine& progress) {
    const io::PointStream input(args.inputs);
    StreamOptions options;
    options.threads = args.engine.threads;
    options.tile_points = args.engine.tile_points;
    options.tmp_dir = args.tmp;
    options.memory_mb = cli::memory_budget_mb(args);
    options.block_points = args.block_points;
    options.progress = [&](double done) { progress.update(done); };
    if (io::streams_curves(format)) {
        const StreamStats stats = reconstruct_streaming_curves(
            [&](const std::function<void(std::span<const Point>)>& visit) { input.scan(visit); }, options,
            [&](const StreamedCurves& curves) { io::write_streamed_curves(args.output, format, curves, writing); });
        return finish_streaming(args, stats, progress);
    }
    if (format == io::Format::png) {  // bounds in the first pass, density in the second (see PngStreamWriter)
        io::PngStreamWriter picture(args.output, writing);
        const auto scan = [&](const std::function<void(std::span<const Point>)>& visit) {
            input.scan([&](std::span<const Point> chunk) {
                picture.add_points(chunk);
                visit(chunk);
            });
            picture.end_pass();
        };
        const StreamStats stats =
            reconstruct_streaming_curves(scan, options, [&](const StreamedCurves& curves) { picture.draw(curves); });
        picture.commit();
        return finish_streaming(args, stats, progress);
    }
    io::StreamWriter output(args.output, format, args.tmp, writing.crs);
    bool first_pass = true;
    const auto scan = [&](const std::function<void(std::span<const Point>)>& visit) {
        input.scan([&](std::span<const Point> chunk) {
            if (first_pass) output.write_points(chunk);
            visit(chunk);
        });
        first_pass = false;
    };
    const StreamStats stats =
        reconstruct_streaming(scan, options, [&](std::span<const Edge> edges) { output.write_edges(edges); });
    output.commit();
    return finish_streaming(args, stats, progress);
}

// `peel reconstruct`.
int run_reconstruct(const std::vector<std::string_view>& argv) {
    cli::ReconstructArgs args = cli::parse_reconstruct(argv);
    const io::Format format = cli::output_format(args);
    io::WriteOptions writing = cli::write_options(args, format);
    std::vector<std::string> outputs{args.output};
    if (!args.report.empty()) outputs.push_back(args.report);
    check_outputs(args.inputs, outputs);
    args.inputs = take_standard_input(std::move(args.inputs), args.tmp);
    cli::carry_input_crs(args, format, writing);

    const bool show_progress = args.progress || (!args.quiet && ::isatty(STDERR_FILENO));
    cli::ProgressLine progress(show_progress ? stderr : nullptr);
    progress.update(0.0);
    if (use_streaming(args, format)) return run_streaming(args, format, writing, progress);

    auto t0 = std::chrono::steady_clock::now();
    const std::vector<Point> points =
        io::read_points(args.inputs, [&](double done) { progress.update(done * kReadEnd); });
    const double read_seconds = seconds_since(t0);

    Options options = args.engine;
    options.progress = [&](double done) { progress.update(kReadEnd + done * (kTilesEnd - kReadEnd)); };
    // Edge formats are written as soon as the edges are final (on the tiled
    // path while the curves are assembled) and appear once the run succeeded.
    std::optional<io::StreamWriter> early;
    double write_seconds = 0.0;
    if (io::StreamWriter::supports(format))
        options.edges_ready = [&](std::span<const Edge> edges) {
            const auto start = std::chrono::steady_clock::now();
            early.emplace(args.output, format, args.tmp, writing.crs);
            early->write_points(points);
            early->write_edges(edges);
            early->sync();  // beside the curves, not after them
            write_seconds += seconds_since(start);
        };
    Reconstruction result = reconstruct(points, options);
    result.stats.stages.insert(result.stats.stages.begin(), StageTime{"read", read_seconds});
    progress.update(kReconstructEnd);

    t0 = std::chrono::steady_clock::now();
    if (early) early->commit();
    else io::write_result(args.output, format, points, result, writing);
    result.stats.stages.push_back(StageTime{"write", write_seconds + seconds_since(t0)});
    progress.finish();

    if (!args.report.empty()) cli::write_text_file(args.report, cli::report_json(args, result.stats));
    if (!args.quiet) std::cerr << cli::summary_text(args, result.stats);
    return kExitOk;
}

// `peel simplify`.
int run_simplify(const std::vector<std::string_view>& argv) {
    const cli::SimplifyArgs args = cli::parse_simplify(argv);
    check_outputs({args.input}, {args.output});
    const std::vector<Point> points = io::read_point_file(take_standard_input({args.input}, "").front());
    const Simplification simplified = simplify(points, args.engine);
    io::write_simplified(args.output, points, simplified);
    if (!args.quiet) std::cerr << cli::noise_text(simplified.stats) << "peel: wrote " << cli::output_name(args.output) << "\n";
    return kExitOk;
}

// `peel generate`.
int run_generate(const std::vector<std::string_view>& argv) {
    const cli::GenerateArgs args = cli::parse_generate(argv);
    generate::SceneSpec spec{args.scene, args.points, args.seed, args.noise, args.outliers};
    generate::Scene scene;
    try {
        scene = generate::generate_scene(spec);
    } catch (const InvalidOption& e) {  // a bad scene spec: exit 2 with the generator's message
        throw cli::UsageError(e.name(), e.value(), e.what());
    }
    const std::string points_path = args.prefix + (args.npy ? ".npy" : ".xy");
    if (args.npy) io::write_points_npy(points_path, scene.points);
    else io::write_points(points_path, scene.points);
    if (!args.no_truth) io::write_edge_list(args.prefix + ".edges", scene.truth);
    // With noise, the truth edges join the noise-free positions: PREFIX.clean.xy (or .npy).
    const bool clean = !args.no_truth && !scene.clean.empty();
    const std::string clean_path = args.prefix + (args.npy ? ".clean.npy" : ".clean.xy");
    if (clean && args.npy) io::write_points_npy(clean_path, scene.clean);
    else if (clean) io::write_points(clean_path, scene.clean);
    if (!args.quiet) {
        std::cerr << "peel: wrote " << points_path << " (" << scene.points.size() << " points)";
        if (!args.no_truth) std::cerr << " and " << args.prefix << ".edges (" << scene.truth.size() << " truth edges)";
        if (clean) std::cerr << ", the noise-free points in " << clean_path;
        std::cerr << "\n";
    }
    return kExitOk;
}

// Prints help for a command, or the overview.
int run_help(const std::vector<std::string_view>& argv) {
    if (argv.empty()) std::cout << kMainHelp;
    else if (argv[0] == "reconstruct") std::cout << cli::reconstruct_help();
    else if (argv[0] == "simplify") std::cout << cli::simplify_help();
    else if (argv[0] == "batch") std::cout << cli::batch_help();
    else if (argv[0] == "evaluate") std::cout << cli::evaluate_help();
    else if (argv[0] == "generate") {
        std::cout << cli::generate_help() << "\nscenes:";
        for (auto kind : generate::scene_kinds()) std::cout << " " << kind;
        std::cout << "\n";
    } else throw cli::UsageError("no help for \"" + std::string(argv[0]) + "\"");
    return kExitOk;
}

// True when the arguments ask for help.
bool wants_help(const std::vector<std::string_view>& argv) {
    for (auto a : argv)
        if (a == "-h" || a == "--help") return true;
    return false;
}

// Dispatches a command line.
int run(const std::vector<std::string_view>& args) {
    if (args.empty()) throw cli::UsageError("missing COMMAND (try: peel help)");
    const std::string_view command = args[0];
    const std::vector<std::string_view> rest(args.begin() + 1, args.end());
    if (command == "--version") {
        std::cout << "peel " << PEEL_VERSION << "\n";
        return kExitOk;
    }
    if (command == "help" || command == "-h" || command == "--help") return run_help(rest);
    if (wants_help(rest)) return run_help({command});
    if (command == "reconstruct") return run_reconstruct(rest);
    if (command == "simplify") return run_simplify(rest);
    if (command == "batch") return cli::run_batch(rest);
    if (command == "generate") return run_generate(rest);
    if (command == "evaluate") return cli::run_evaluate(rest);
    throw cli::UsageError("unknown command \"" + std::string(command) + "\" (try: peel help)");
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(std::vector<std::string_view>(argv + 1, argv + argc));
    } catch (const FileError& e) {  // io::IoError among them
        std::cerr << "peel: " << e.what() << "\n";
        return kExitIo;
    } catch (const InvalidOption& e) {  // cli::UsageError, the generator's and the scorer's checks among them
        std::cerr << "peel: " << e.what() << "\n";
        return kExitUsage;
    } catch (const TooManyPoints& e) {  // exit 2 as when it was a std::invalid_argument
        std::cerr << "peel: " << e.what() << "\n";
        return kExitUsage;
    } catch (const std::bad_alloc&) {
        std::cerr << "peel: out of memory\n";
        return kExitIo;
    } catch (const std::exception& e) {
        std::cerr << "peel: " << e.what() << "\n";
        return kExitIo;
    }
}
