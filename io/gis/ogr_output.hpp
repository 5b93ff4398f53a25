// GIS outputs through GDAL/OGR: GeoPackage, Shapefile, FlatGeobuf and any
// OGR vector driver by name, with the GeoJSON's features and properties.
// GDAL stays in io/gis/ogr_output.cpp (io/gis/ogr_missing.cpp when peel is
// built without it).
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "peel/curves.hpp"
#include "peel/types.hpp"
#include "write/writers_internal.hpp"

namespace peel::io::detail {

// An OGR dataset written feature by feature into a scratch copy, then copied
// onto its path (or, for a Shapefile, its component files) through AtomicFile,
// so symlinks, FIFOs and devices are honoured and a failed run leaves nothing.
class OgrOutput {
public:
    // driver: an OGR driver name ("GPKG"); crs: a CRS GDAL reads, or empty; the
    // scratch copy goes to spool_dir (TMPDIR, else /tmp, when empty). Throws IoError.
    OgrOutput(std::string path, std::string driver, const std::string& crs, const std::string& spool_dir);
    ~OgrOutput();
    OgrOutput(const OgrOutput&) = delete;
    OgrOutput& operator=(const OgrOutput&) = delete;

    // How many passes over the shapes a writer makes: two where polygons, open
    // curves and isolated points have layers of their own (every polygon goes
    // before the first open curve: KML, GML and others write one layer after
    // another), else one, in curve order.
    int passes() const;
    // True when a shape (an open curve or not) is added on pass `pass`.
    bool adds(bool open, int pass) const { return passes() == 1 || open == (pass == 1); }
    // Adds a polygon with its holes, or an open curve (an outer curve of kind open); id: its outer curve's.
    void add_shape(const Polygon& shape, std::span<const Point> points, const Curves& curves, std::size_t id);
    // Adds a face (a polygon of kind face).
    void add_face(const Face& face, std::span<const Point> points, std::size_t id);
    // Adds a MultiPoint feature of kind "isolated" or "junction" of count points, given in batches.
    void add_points(std::string_view kind, std::size_t id, std::size_t count, const PointBatches& batches);
    // Completes the dataset and puts it in place. Throws IoError.
    void commit();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace peel::io::detail
