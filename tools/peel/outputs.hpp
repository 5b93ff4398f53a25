// What the writers need besides the output path, shared by `reconstruct` and
// `batch`: the GIS formats' driver, the CRS (--crs, or the inputs'), checks
// that fail before anything is read.
#pragma once

#include <cstddef>
#include <string>

#include "options.hpp"
#include "peel/io/writers.hpp"

namespace peel::cli {

// The format --format names. Throws UsageError listing every format when it names none.
io::Format format_option(const std::string& name);

// The output format: --format if given, else the extension of OUTPUT. Throws UsageError.
io::Format output_format(const ReconstructArgs& args);

// The memory budget in MiB: --memory, else 80 % of the physical memory
// shared by ranks_on_node runs (peel-mpi's ranks on one node).
std::size_t memory_budget_mb(const ReconstructArgs& args, double ranks_on_node = 1.0);

// Why the streaming path cannot run these arguments; empty when it can.
std::string streaming_blocker(const ReconstructArgs& args, io::Format format);

// Writes text to path atomically (a temporary file renamed into place).
void write_text_file(const std::string& path, const std::string& text);

// True for the formats that carry a CRS given by the inputs (GeoJSON only takes one given by --crs).
bool carries_crs(io::Format format);

// Checks --crs: GDAL reads it, and a GeoJSON output can name it (by authority
// and code); formats that carry no CRS get a warning. Returns its one-line text.
std::string check_crs(const ReconstructArgs& args, io::Format format);

// Without --crs, the CRS the inputs name (LAS records, a PLY comment) goes to
// the outputs that carry one; GDAL must read it. Throws UsageError.
void carry_input_crs(const ReconstructArgs& args, io::Format format, io::WriteOptions& writing);

// The writers' options, checked before anything is read: the GIS formats need
// GDAL and an OGR driver that writes, --crs a CRS GDAL reads. Throws UsageError.
io::WriteOptions write_options(const ReconstructArgs& args, io::Format format);

}  // namespace peel::cli
