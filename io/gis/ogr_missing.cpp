// The GIS outputs in a build without GDAL: every use says what is missing.

#include "gis/ogr_output.hpp"
#include "peel/io/error.hpp"
#include "peel/io/gis.hpp"

namespace peel::io {
namespace {

constexpr const char* kWithout = "peel was built without GDAL (install libgdal-dev, rerun tools/build.sh)";

}  // namespace

bool gdal_available() { return false; }

CrsInfo read_crs(const std::string& user_input) {
    throw InvalidOption("--crs", user_input, kWithout, std::string("--crs: ") + kWithout);
}

bool ogr_driver_writes(const std::string&) { return false; }

std::string ogr_extension(const std::string&) { return "out"; }

namespace detail {

struct OgrOutput::Impl {};

OgrOutput::OgrOutput(std::string path, std::string driver, const std::string&, const std::string&) {
    throw IoError(path, 0, "the " + driver + " output needs GDAL: " + kWithout);
}

OgrOutput::~OgrOutput() = default;

int OgrOutput::passes() const { return 1; }

void OgrOutput::add_shape(const Polygon&, std::span<const Point>, const Curves&, std::size_t) {}

void OgrOutput::add_face(const Face&, std::span<const Point>, std::size_t) {}

void OgrOutput::add_points(std::string_view, std::size_t, std::size_t, const PointBatches&) {}

void OgrOutput::commit() {}

}  // namespace detail
}  // namespace peel::io
