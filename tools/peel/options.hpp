// Command-line options of the peel program, each declared once in a table
// that parsing, --help and the run report share.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "peel/reconstruct.hpp"
#include "peel/stream.hpp"

namespace peel::cli {

using peel::Options;
using peel::StreamOptions;

// A command line the user got wrong (exit code 2).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Arguments of `peel reconstruct`.
struct ReconstructArgs {
    std::vector<std::string> inputs;  // read in this order; ids continue across files
    std::string output;
    std::string format;
    std::string crs;  // --crs: written where the format carries one
    unsigned tiles = Options{}.tiles;  // the engine's defaults, declared once in peel::Options
    unsigned threads = Options{}.threads;
    std::size_t tile_points = Options{}.tile_points;
    StageParameter mu;
    bool keep_uncovered = Options{}.keep_uncovered;
    bool refine = Options{}.refine;
    StageParameter theta;
    bool drop_chains = Options{}.drop_chains;
    bool drop_chains_when_outliers = Options{}.drop_chains_when_outliers;
    double jump_ratio = Options{}.jump_ratio;
    std::string report;
    bool quiet = false;
    bool progress = false;  // --progress: the progress line even when stderr is not a terminal
    bool stream = false;    // --stream: the streaming path even when the input fits the memory budget
    std::string tmp;        // spill folder of the streaming path
    std::size_t memory_mb = 0;  // memory budget; 0: 80 % of the physical memory
    std::size_t block_points = StreamOptions{}.block_points;
    unsigned width = 0, height = 0;  // --size (.png); width 0: the default, height 0: from the data
    std::string svg_points;          // --svg-points (.svg): all, sample or none; empty: the default (sample)
};

// Arguments of `peel batch`: each input reconstructed on its own with `job`'s options.
struct BatchArgs {
    ReconstructArgs job;  // the reconstruct options every input runs with (its inputs and output unused)
    std::string out_dir;
    unsigned jobs = 0;    // inputs at once; 0: as many as the cores allow
    bool skip_existing = false;
    std::string report;
    bool quiet = false;
    bool progress = false;
};

// Arguments of `peel simplify`.
struct SimplifyArgs {
    std::string input;
    std::string output;
    unsigned tiles = Options{}.tiles;
    unsigned threads = Options{}.threads;
    std::size_t tile_points = Options{}.tile_points;
    StageParameter mu;
    bool keep_uncovered = Options{}.keep_uncovered;
    bool quiet = false;
};

// Arguments of `peel generate`.
struct GenerateArgs {
    std::string scene;
    std::string prefix;
    std::size_t points = 10000;
    std::uint64_t seed = 1;
    double noise = 0.0;
    double outliers = 0.0;
    bool npy = false;       // --npy: points as PREFIX.npy instead of PREFIX.xy
    bool no_truth = false;  // --no-truth: skip PREFIX.edges
    bool quiet = false;
};

// Arguments of `peel evaluate`.
struct EvaluateArgs {
    std::string points;
    std::string truth;
    std::string result;
    std::string clean;  // the noise-free positions of the points: the truth's geometry
    bool json = false;
};

// One option: its spelling, help, default and how it reads and shows its member.
template <class Args>
struct OptionSpec {
    std::string_view name;        // "--tiles"
    std::string_view short_name;  // "-o" or empty
    std::string_view value_name;  // "N"; empty for a flag
    std::string_view help;
    std::function<void(Args&, std::string_view)> set;
    std::function<std::string(const Args&)> show;
};

// The option tables.
const std::vector<OptionSpec<ReconstructArgs>>& reconstruct_options();
const std::vector<OptionSpec<GenerateArgs>>& generate_options();
const std::vector<OptionSpec<SimplifyArgs>>& simplify_options();
const std::vector<OptionSpec<EvaluateArgs>>& evaluate_options();
// Batch's own options, then every reconstruct option that applies to one input.
const std::vector<OptionSpec<BatchArgs>>& batch_options();

// Parses the arguments after the subcommand name. Throws UsageError.
ReconstructArgs parse_reconstruct(const std::vector<std::string_view>& argv);
GenerateArgs parse_generate(const std::vector<std::string_view>& argv);
SimplifyArgs parse_simplify(const std::vector<std::string_view>& argv);

// Parses a μ or ϑ value: a number, "auto", or (spacing_allowed) a multiple like "4x".
StageParameter parse_stage_parameter(std::string_view name, std::string_view text, bool spacing_allowed);

// Shows a μ or ϑ value the way parse_stage_parameter reads it ("off" when off).
std::string show_stage_parameter(const StageParameter& p);

// The engine options the reconstruct arguments ask for (the CLI and the Python module).
Options engine_options(const ReconstructArgs& args);
EvaluateArgs parse_evaluate(const std::vector<std::string_view>& argv);
BatchArgs parse_batch(const std::vector<std::string_view>& argv);
std::string batch_help();

// Help text of a subcommand, built from its table.
std::string reconstruct_help();
std::string generate_help();
std::string simplify_help();
std::string evaluate_help();

}  // namespace peel::cli
