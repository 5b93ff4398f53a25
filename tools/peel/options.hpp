// Command-line options of the peel program, each declared once in a table
// that parsing, --help, the run report, batch and the Python keywords share.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "peel/errors.hpp"
#include "peel/reconstruct.hpp"
#include "peel/stream.hpp"

namespace peel::cli {

using peel::Options;
using peel::StreamOptions;

// A command line the user got wrong (exit code 2): an InvalidOption whose
// name() is the flag at fault ("--size"; empty for a missing command or
// input) and whose what() is the message printed after "peel: ".
class UsageError : public InvalidOption {
public:
    explicit UsageError(const std::string& message) : InvalidOption("", "", message, message) {}
    UsageError(std::string option, const std::string& message)
        : InvalidOption(std::move(option), "", message, message) {}
    UsageError(std::string option, std::string value, const std::string& message)
        : InvalidOption(std::move(option), std::move(value), message, message) {}
};

// Arguments of `peel reconstruct`.
struct ReconstructArgs {
    std::vector<std::string> inputs;  // read in this order; ids continue across files
    std::string output;
    std::string format;
    std::string crs;  // --crs: written where the format carries one
    Options engine;   // the engine options, with the defaults peel::Options declares
    std::string report;
    bool quiet = false;
    bool progress = false;  // --progress: the progress line even when stderr is not a terminal
    bool stream = false;    // --stream: the streaming path even when the input fits the memory budget
    std::string tmp;        // spill folder of the streaming path
    std::size_t memory_mb = 0;  // memory budget; 0: 80 % of the physical memory (StreamOptions takes the result)
    std::size_t block_points = StreamOptions{}.block_points;
    unsigned width = 0;      // --size (.png): the width; 0: the default
    unsigned height = 0;     // --size: the height; 0: from the data
    std::string svg_points;  // --svg-points (.svg): all, sample or none; empty: the default (sample)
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
    Options engine;  // the engine options simplify takes (path, threads, tile points, mu, keep_uncovered)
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

// Which runs a `peel reconstruct` option applies to.
enum class Scope : std::uint8_t {
    run,      // one command line only: its output, report, terminal and streaming path
    writing,  // also every input of `peel batch`: how its output is written
    engine,   // also every input of `peel batch` and the Python keywords: the reconstruction itself
};

// One option: its spelling and help, and how it reads and shows the member it
// sets; its default is that member's in a default-constructed Args.
template <class Args>
struct OptionSpec {
    std::string_view name;        // "--tiles"
    std::string_view short_name;  // "-o" or empty
    std::string_view value_name;  // "N"; empty for a flag
    std::string help;
    std::function<void(Args&, std::string_view)> set;
    std::function<std::string(const Args&)> show;
    Scope scope = Scope::run;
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

// The names of the formats peel writes itself (gis false) or through GDAL
// (gis true), from io's list; the OGR one as "ogr:DRIVER".
std::vector<std::string> format_names(bool gis);

// The words joined by ", ", the last two by last_join (", " or " or ").
std::string join_words(const std::vector<std::string>& words, std::string_view last_join);
EvaluateArgs parse_evaluate(const std::vector<std::string_view>& argv);
BatchArgs parse_batch(const std::vector<std::string_view>& argv);
std::string batch_help();

// Help text of a subcommand, built from its table.
std::string reconstruct_help();
std::string generate_help();
std::string simplify_help();
std::string evaluate_help();

}  // namespace peel::cli
