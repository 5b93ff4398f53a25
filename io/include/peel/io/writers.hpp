// Writers for reconstruction results, chosen by file extension or name.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "peel/io/atomic_file.hpp"
#include "peel/reconstruct.hpp"
#include "peel/stream.hpp"

namespace peel::io {

// Output formats of `peel reconstruct`; gpkg, shp, fgb and ogr (any OGR driver,
// named in WriteOptions) are written through GDAL, png through libpng.
enum class Format { edges, geojson, wkt, csv, svg, geojsonl, obj, ply, gpkg, shp, fgb, ogr, png };

// The format named by s ("edges", "geojson", "ply", "gpkg", "ogr:DRIVER", ...), if any.
std::optional<Format> parse_format(std::string_view s);

// The OGR driver a format is written with: "GPKG", "ESRI Shapefile", "FlatGeobuf",
// or DRIVER of a format named "ogr:DRIVER"; empty for the formats peel writes itself.
std::string ogr_driver(Format f, std::string_view format_name = {});

// True for the formats written through GDAL.
inline bool is_gis_format(Format f) { return f == Format::gpkg || f == Format::shp || f == Format::fgb || f == Format::ogr; }

// Which input points an .svg draws (--svg-points): every input point as a dot,
// every isolated point as a cross and every curve vertex; at most
// kSvgSampleDots dots (every k-th input id) with crosses for at most
// kSvgMaxCrosses isolated points, small red dots (every k-th) for more, and the
// curve vertices a quarter pixel apart; or no input points, the rest as in sample.
enum class SvgPoints { all, sample, none };
constexpr std::size_t kSvgSampleDots = 20000;
constexpr std::size_t kSvgMaxCrosses = 500;

// The .png size (--size): kPngDefaultWidth wide by default; a height of 0 is
// taken from the data's aspect (between a quarter and twice the width).
constexpr unsigned kPngDefaultWidth = 1024;
constexpr unsigned kPngMinSide = 16, kPngMaxSide = 32768;
constexpr std::uint64_t kPngMaxPixels = std::uint64_t{1} << 28;  // 16384 x 16384: 1.3 GiB of grids

// What a writer needs besides the path and the format.
struct WriteOptions {
    std::string ogr_driver;  // the OGR driver of a GIS format (see ogr_driver)
    std::string crs;         // a CRS GDAL reads (--crs): written where the format carries one (GIS layers, GeoJSON)
    std::string spool_dir;   // scratch copies (--tmp); TMPDIR, else /tmp, when empty
    unsigned width = kPngDefaultWidth;  // .png pixels (--size WxH)
    unsigned height = 0;                // 0: from the data's aspect
    SvgPoints svg_points = SvgPoints::sample;
};

// True when this peel was built with libpng (the .png format).
bool png_available();

// Reads a --size value: "WxH" or "W" (the height then from the data), each side
// kPngMinSide to kPngMaxSide pixels, at most kPngMaxPixels in all. Throws
// peel::InvalidOption ("--size") with a message naming the value.
std::pair<unsigned, unsigned> parse_picture_size(std::string_view text);

// The format implied by a path's extension, if any.
std::optional<Format> format_from_path(std::string_view path);

// The canonical name of a format.
std::string_view format_name(Format f);

// Every format once, in the order help texts list them (their names: format_name).
std::vector<Format> formats();

// Writes result in format f to path atomically. Throws IoError.
void write_result(const std::string& path, Format f, std::span<const Point> points,
                  const Reconstruction& result, const WriteOptions& options = {});

// Writes a plain edge list ("i j" per line) atomically; used for ground truth too.
void write_edge_list(const std::string& path, std::span<const Edge> edges);

// Writes the points `simplify` retained as "x y id role" lines (role: centre or
// kept), after a header line, in id order, atomically.
void write_simplified(const std::string& path, std::span<const Point> points, const Simplification& simplified);

// Writes a streaming run's output as it comes: .edges ("i j" lines), .obj
// (every point as a "v x y 0" line first, then "l i j" lines, 1-based) or .ply
// (a header of fixed length reserved first, the point and edge records, then
// the header with the real counts written over the reservation at commit()):
// the bytes of write_result. The file appears at commit(), and not at all
// when the writer is destroyed first.
class StreamWriter {
public:
    // True for the formats this writer can stream.
    static bool supports(Format f) { return f == Format::edges || f == Format::obj || f == Format::ply; }

    // Throws IoError when the output cannot be created; spool_dir: see AtomicFile;
    // crs: the .ply header's "comment crs" line (one line; none when empty).
    StreamWriter(std::string path, Format format, const std::string& spool_dir = {}, std::string crs = {});
    // Appends points in id order, all before the first edge (.obj, .ply; ignored for .edges).
    void write_points(std::span<const Point> points);
    // Appends edges. Throws IoError.
    void write_edges(std::span<const Edge> edges);
    // Flushes and fsyncs what was written so far, so that commit() has little left to wait for. Throws IoError.
    void sync() { file_.sync(); }
    // Completes the header (.ply), flushes and renames onto the path. Throws IoError (disk full included).
    void commit();

private:
    AtomicFile file_;
    Format format_;
    std::string crs_;
    std::uint64_t points_ = 0;  // written so far
    std::uint64_t edges_ = 0;
    bool edges_begun_ = false;
};

// True for the curve formats a streaming run writes from its curves alone (not .svg, which draws
// every input point, nor .png, which counts them: PngStreamWriter).
inline bool streams_curves(Format f) {
    return f == Format::csv || f == Format::geojsonl || f == Format::geojson || f == Format::wkt || is_gis_format(f);
}

// Writes a streaming run's curves as .csv, .geojsonl, .geojson, .wkt or a GIS format
// atomically: what write_result writes for the same points in memory (the same bytes
// for peel's own formats, the same features for GIS ones, a transaction per 10^5). Throws IoError.
void write_streamed_curves(const std::string& path, Format f, const StreamedCurves& curves,
                           const WriteOptions& options = {});

// Draws a streaming run's .png in memory bounded by the picture (O(width x
// height), never the points): the points' bounds in the run's first pass, their
// density in its second, then the curves; the bytes write_result writes for the
// same points and result. The file appears at commit(), and not at all when the
// writer is destroyed first.
class PngStreamWriter {
public:
    // Throws IoError when the output cannot be created or peel has no libpng; spool_dir: see AtomicFile.
    PngStreamWriter(std::string path, const WriteOptions& options);
    ~PngStreamWriter();
    PngStreamWriter(const PngStreamWriter&) = delete;
    PngStreamWriter& operator=(const PngStreamWriter&) = delete;
    // Takes the points of one pass of the input, in id order, a chunk at a time:
    // the first pass for the bounds, the second for the density; later ones are ignored.
    void add_points(std::span<const Point> points);
    // Ends a pass.
    void end_pass();
    // Draws the curves and the isolated points over the density.
    void draw(const StreamedCurves& curves);
    // Encodes the picture and renames it onto the path. Throws IoError.
    void commit();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Writes points as "x y" lines atomically.
void write_points(const std::string& path, std::span<const Point> points);

// Writes points as an NPY array of shape (N, 2), float64, atomically.
void write_points_npy(const std::string& path, std::span<const Point> points);

}  // namespace peel::io
