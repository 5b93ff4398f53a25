// What peel's GIS support (GDAL/OGR) can do in this build, and coordinate
// reference systems as GDAL reads them.
#pragma once

#include <string>

namespace peel::io {

// True when peel was built with GDAL (the .gpkg, .shp, .fgb and ogr:DRIVER outputs, --crs).
bool gdal_available();

// A CRS read by GDAL's SetFromUserInput ("EPSG:25832", WKT, PROJJSON, ...).
struct CrsInfo {
    std::string name;  // e.g. "ETRS89 / UTM zone 32N"
    std::string urn;   // "urn:ogc:def:crs:EPSG::25832"; empty when it has no authority code
    std::string text;  // one line GDAL reads back as this CRS: "EPSG:25832", else its WKT2 on one line
};

// Reads a CRS; throws peel::InvalidOption ("--crs") with GDAL's reason when it cannot.
CrsInfo read_crs(const std::string& user_input);

// The URN a GeoJSON "crs" member names a CRS by; throws peel::InvalidOption
// ("--crs") when GDAL cannot read it or it has no authority code to name it by.
std::string geojson_crs_urn(const std::string& crs);

// True when an OGR driver of that name exists and can create vector datasets.
bool ogr_driver_writes(const std::string& driver);

// The file extension GDAL gives a driver's datasets ("gpkg"), else "out".
std::string ogr_extension(const std::string& driver);

}  // namespace peel::io
