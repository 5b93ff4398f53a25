// The .geojsonl format: newline-delimited GeoJSON, one Feature per line (GeoJSON Sequence without RS).
#include "write/writers_internal.hpp"

namespace peel::io::detail {

// The features of the .geojson writer, each on its own line, written as they go.
void write_geojsonl(const std::string& path, std::span<const Point> points, const Reconstruction& result) {
    AtomicFile out(path);
    write_geojson_features(out, points, result, kGeojsonlSeparators);
    out.commit();
}

}  // namespace peel::io::detail
