// The JSON run report and the short stderr summary of `peel reconstruct`.
#pragma once

#include <string>
#include <string_view>

#include "options.hpp"
#include "peel/reconstruct.hpp"
#include "peel/stream.hpp"

namespace peel::cli {

// The report as JSON text: options, counts and time per stage.
// A JSON string literal: s quoted, with quotes, backslashes and control characters escaped.
std::string json_string(std::string_view s);

std::string report_json(const ReconstructArgs& args, const Stats& stats);

// The noise (and, when ϑ ran, crossing) lines of the summary.
std::string noise_text(const Stats& stats);

// The report of a streaming run.
std::string stream_report_json(const ReconstructArgs& args, const StreamStats& stats);

// The stderr summary of a streaming run.
std::string stream_summary_text(const ReconstructArgs& args, const StreamStats& stats);

// A few human lines about a run, for stderr.
std::string summary_text(const ReconstructArgs& args, const Stats& stats);

// An output path as the summary names it ("-" is standard output).
inline std::string output_name(const std::string& path) { return path == "-" ? "standard output" : path; }

}  // namespace peel::cli
