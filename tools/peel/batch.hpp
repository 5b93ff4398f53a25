// `peel batch`: many inputs, each reconstructed on its own, several at once.
#pragma once

#include <string_view>
#include <vector>

#include "options.hpp"

namespace peel::cli {

// Runs `peel batch` on the arguments after the command name; returns the exit code
// (1 when any input failed). Throws UsageError before anything runs.
int run_batch(const std::vector<std::string_view>& argv);

}  // namespace peel::cli
