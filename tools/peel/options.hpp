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

namespace peel::cli {

using peel::Options;

// A command line the user got wrong (exit code 2).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Arguments of `peel reconstruct`.
struct ReconstructArgs {
    std::vector<std::string> inputs;  // read in this order; ids continue across files
    std::string output;
    std::string format;
    unsigned tiles = Options{}.tiles;  // the engine's defaults, declared once in peel::Options
    unsigned threads = Options{}.threads;
    std::size_t tile_points = Options{}.tile_points;
    std::string report;
    bool quiet = false;
    bool progress = false;  // --progress: the progress line even when stderr is not a terminal
};

// Arguments of `peel generate`.
struct GenerateArgs {
    std::string scene;
    std::string prefix;
    std::size_t points = 10000;
    std::uint64_t seed = 1;
    double noise = 0.0;
    double outliers = 0.0;
    bool quiet = false;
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

// Parses the arguments after the subcommand name. Throws UsageError.
ReconstructArgs parse_reconstruct(const std::vector<std::string_view>& argv);
GenerateArgs parse_generate(const std::vector<std::string_view>& argv);

// Help text of a subcommand, built from its table.
std::string reconstruct_help();
std::string generate_help();

}  // namespace peel::cli
