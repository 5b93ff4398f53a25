// `peel evaluate`: scores a reconstruction against ground truth.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "peel/evaluate/metrics.hpp"

namespace peel::cli {

// Runs `peel evaluate` on the arguments after the subcommand; returns the exit code.
int run_evaluate(const std::vector<std::string_view>& argv);

// The human-readable report.
std::string evaluation_text(const evaluate::Evaluation& e);

// The JSON report (infinite distances as null).
std::string evaluation_json(const evaluate::Evaluation& e);

}  // namespace peel::cli
