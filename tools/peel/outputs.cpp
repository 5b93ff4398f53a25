// The writers' options and the CRS checks of `reconstruct` and `batch`.
#include "outputs.hpp"

#include <unistd.h>

#include <iostream>
#include <stdexcept>
#include <vector>

#include "peel/io/atomic_file.hpp"
#include "peel/io/gis.hpp"
#include "peel/io/point_stream.hpp"

namespace peel::cli {

io::Format format_option(const std::string& name) {
    if (const auto format = io::parse_format(name)) return *format;
    std::vector<std::string> names = format_names(false);
    for (std::string& gis : format_names(true)) names.push_back(std::move(gis));
    throw UsageError("--format", name, "--format: unknown format \"" + name + "\" (" + join_words(names, ", ") + ")");
}

bool carries_crs(io::Format format) { return io::is_gis_format(format) || format == io::Format::ply; }

std::string check_crs(const ReconstructArgs& args, io::Format format) {
    io::CrsInfo crs;
    try {
        crs = io::read_crs(args.crs);
        if (format == io::Format::geojson) io::geojson_crs_urn(args.crs);
    } catch (const InvalidOption& e) {
        throw UsageError(e.name(), e.value(), e.what());
    }
    if (!carries_crs(format) && format != io::Format::geojson && !args.quiet)
        std::cerr << "peel: warning: ." << io::format_name(format) << " carries no CRS; --crs is not written\n";
    return crs.text;
}

void carry_input_crs(const ReconstructArgs& args, io::Format format, io::WriteOptions& writing) {
    if (!args.crs.empty() || !carries_crs(format) || !io::gdal_available()) return;
    const std::string named = io::inputs_crs(args.inputs);
    if (named.empty()) return;
    try {
        writing.crs = io::read_crs(named).text;
    } catch (const InvalidOption&) {
        throw UsageError("--crs", named, "the inputs name a CRS GDAL cannot read (" + named + "); give one with --crs");
    }
}

io::WriteOptions write_options(const ReconstructArgs& args, io::Format format) {
    io::WriteOptions options;
    options.ogr_driver = io::ogr_driver(format, args.format);
    options.spool_dir = args.tmp;
    if (io::is_gis_format(format) && !io::gdal_available())
        throw UsageError("." + std::string(io::format_name(format)) + " is written through GDAL, and this peel "
                         "was built without it (install libgdal-dev, rerun tools/build.sh)");
    if (io::is_gis_format(format) && !io::ogr_driver_writes(options.ogr_driver))
        throw UsageError("--format", options.ogr_driver,
                         "--format: GDAL has no driver \"" + options.ogr_driver + "\" that writes vector data "
                         "(ogrinfo --formats lists them)");
    if (format == io::Format::shp && (args.output == "-" || args.output.starts_with("/dev/")))
        throw UsageError("a Shapefile is several files; -o must name a .shp file in a folder");
    if (!args.crs.empty()) options.crs = check_crs(args, format);
    if (format == io::Format::png && !io::png_available())
        throw UsageError(".png is written through libpng, and this peel was built without it (install libpng-dev, "
                         "rerun tools/build.sh)");
    if (args.width != 0) {
        options.width = args.width;
        options.height = args.height;
    }
    if (args.svg_points == "all") options.svg_points = io::SvgPoints::all;
    if (args.svg_points == "none") options.svg_points = io::SvgPoints::none;
    if (args.width != 0 && format != io::Format::png && !args.quiet)
        std::cerr << "peel: warning: --size sizes .png pictures; ." << io::format_name(format) << " ignores it\n";
    if (!args.svg_points.empty() && format != io::Format::svg && !args.quiet)
        std::cerr << "peel: warning: --svg-points applies to .svg; ." << io::format_name(format) << " ignores it\n";
    return options;
}

io::Format output_format(const ReconstructArgs& args) {
    if (!args.format.empty()) return format_option(args.format);
    if (auto f = io::format_from_path(args.output)) return *f;
    if (args.output == "-") throw UsageError("-o - writes to standard output; name its format with --format");
    throw UsageError("cannot tell the format of \"" + args.output + "\" from its extension; use --format");
}

std::size_t memory_budget_mb(const ReconstructArgs& args, double ranks_on_node) {
    if (args.memory_mb > 0) return args.memory_mb;
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page_size = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return std::size_t{1} << 20;
    return static_cast<std::size_t>(double(pages) * double(page_size) * 0.8 / ranks_on_node / double(1 << 20));
}

void write_text_file(const std::string& path, const std::string& text) {
    io::AtomicFile file(path);
    file.write(text);
    file.commit();
}

std::string streaming_blocker(const ReconstructArgs& args, io::Format format) {
    if (!io::StreamWriter::supports(format) && !io::streams_curves(format) && format != io::Format::png)
        return "the streaming path does not write ." + std::string(io::format_name(format)) +
               " (it draws every input point)";
    if (args.engine.mu.on()) return "the streaming path has no --mu";
    if (args.engine.theta.on()) return "the streaming path has no --theta";
    if (args.engine.drop_chains) return "the streaming path has no --drop-chains";
    if (args.engine.jump_ratio > 0.0) return "the streaming path has no --jump-ratio";
    if (args.engine.path == Options::Path::global) return "--tiles 1 asks for the global path";
    return "";
}

}  // namespace peel::cli
