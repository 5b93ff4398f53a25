// GIS outputs through GDAL/OGR (the one translation unit that includes GDAL).
#include "gis/ogr_output.hpp"

#include <stdlib.h>

#include <algorithm>
#include <array>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "peel/io/error.hpp"
#include "peel/io/gis.hpp"
#include "spool/spool.hpp"

namespace peel::io {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kFeaturesPerTransaction = 100000;  // bounds what the driver holds in memory

// Registers GDAL's drivers once.
void register_drivers() {
    static std::once_flag once;
    std::call_once(once, [] { GDALAllRegister(); });
}

// GDAL's last error message, or a fallback.
std::string gdal_reason() {
    const char* message = CPLGetLastErrorMsg();
    return message && *message ? message : "no reason given";
}

// Runs f with GDAL's messages kept off stderr (peel reports them itself).
template <class F>
auto quietly(F f) {
    CPLErrorReset();
    CPLPushErrorHandler(CPLQuietErrorHandler);
    struct Pop {
        ~Pop() { CPLPopErrorHandler(); }
    } pop;
    return f();
}

// The spatial reference of a CRS text, in x/y (easting/northing, longitude/latitude) axis order.
OGRSpatialReference read_spatial_reference(const std::string& text) {
    OGRSpatialReference srs;
    if (quietly([&] { return srs.SetFromUserInput(text.c_str()); }) != OGRERR_NONE)
        throw InvalidOption("--crs", text, "GDAL cannot read it: " + gdal_reason(),
                            "--crs: GDAL cannot read \"" + text + "\": " + gdal_reason());
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    return srs;
}

// True when a driver's metadata says YES to a capability.
bool has_capability(GDALDriver* driver, const char* item) {
    const char* value = driver->GetMetadataItem(item);
    return value && CPLTestBool(value);
}

// The driver, if it exists and creates vector datasets.
GDALDriver* vector_writer(const std::string& name) {
    register_drivers();
    GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(name.c_str());
    if (!driver) return nullptr;
    return has_capability(driver, GDAL_DCAP_VECTOR) && has_capability(driver, GDAL_DCAP_CREATE) ? driver : nullptr;
}

// The last component of a path without its extension.
std::string stem_of(const std::string& path) { return fs::path(path).stem().string(); }

// Copies the file at from into out and commits out. Throws IoError.
void copy_into(const std::string& from, AtomicFile& out) {
    std::FILE* in = std::fopen(from.c_str(), "rb");
    if (!in) throw IoError(out.path(), 0, "cannot read GDAL's scratch copy " + from);
    std::vector<char> buffer(std::size_t{1} << 20);
    std::size_t n;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), in)) > 0) out.write(std::string_view(buffer.data(), n));
    const bool failed = std::ferror(in);
    std::fclose(in);
    if (failed) throw IoError(out.path(), 0, "cannot read GDAL's scratch copy " + from);
    out.commit();
}

}  // namespace

bool gdal_available() { return true; }

CrsInfo read_crs(const std::string& user_input) {
    OGRSpatialReference srs = read_spatial_reference(user_input);
    CrsInfo info;
    info.name = srs.GetName() ? srs.GetName() : user_input;
    if (!srs.GetAuthorityCode(nullptr)) quietly([&] { return srs.AutoIdentifyEPSG(); });
    const char* authority = srs.GetAuthorityName(nullptr);
    const char* code = srs.GetAuthorityCode(nullptr);
    if (authority && code) {
        const std::string a = authority, c = code;
        info.urn = a == "OGC" && c == "CRS84" ? "urn:ogc:def:crs:OGC:1.3:CRS84" : "urn:ogc:def:crs:" + a + "::" + c;
        info.text = a + ":" + c;
        return info;
    }
    const char* const options[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
    char* wkt = nullptr;
    if (srs.exportToWkt(&wkt, options) == OGRERR_NONE && wkt) info.text = wkt;
    CPLFree(wkt);
    if (info.text.empty())
        throw InvalidOption("--crs", user_input, "GDAL cannot write it as WKT",
                            "--crs: GDAL cannot write \"" + user_input + "\" as WKT");
    return info;
}

bool ogr_driver_writes(const std::string& driver) { return vector_writer(driver) != nullptr; }

std::string ogr_extension(const std::string& driver) {
    GDALDriver* writer = vector_writer(driver);
    const char* extension = writer ? writer->GetMetadataItem(GDAL_DMD_EXTENSION) : nullptr;
    return extension && *extension ? extension : "out";
}

namespace detail {

namespace {

// A polygon of closed rings, the outer one first.
OGRPolygon* polygon_of(std::span<const std::span<const PointId>> rings, std::span<const Point> points) {
    auto* polygon = new OGRPolygon;
    for (const std::span<const PointId> ids : rings) {
        auto* ring = new OGRLinearRing;
        for (PointId v : ids) ring->addPoint(points[v].x, points[v].y);
        ring->closeRings();
        polygon->addRingDirectly(ring);
    }
    return polygon;
}

}  // namespace

struct OgrOutput::Impl {
    std::string path, driver_name, spool_dir;
    bool shapefile = false;
    std::string scratch;       // folder of the scratch copy
    std::string dataset_path;  // the scratch dataset (the folder itself for a Shapefile)
    GDALDataset* dataset = nullptr;
    bool layered = false;                   // a layer per kind; else one layer "curves" of any geometry
    std::string layer_base;                 // a Shapefile's layer names start with its name
    std::optional<OGRSpatialReference> srs;
    std::array<OGRLayer*, 3> layers{};      // by Kind, created when their first feature comes (KML, GML
                                            // and others write one layer after another)
    bool keeps_fids = false;  // the FID is the feature id (GeoPackage, SQLite); other drivers number features
    bool transactions = false;
    std::size_t pending = 0;  // features in the open transaction

    // An IoError naming the output.
    IoError failure(const std::string& what) const { return IoError(path, 0, what); }

    void create(GDALDriver* driver, const std::string& crs) {
        const std::string pattern = scratch_folder(spool_dir) + "/peel-ogr-XXXXXX";
        std::vector<char> name(pattern.begin(), pattern.end());
        name.push_back('\0');
        if (!::mkdtemp(name.data())) throw failure("cannot create a scratch folder in " + scratch_folder(spool_dir));
        scratch = name.data();
        const char* extension = driver->GetMetadataItem(GDAL_DMD_EXTENSION);
        dataset_path = shapefile ? scratch : scratch + "/output" + (extension ? std::string(".") + extension : "");
        dataset = quietly([&] { return driver->Create(dataset_path.c_str(), 0, 0, 0, GDT_Unknown, nullptr); });
        if (!dataset) throw failure("GDAL's " + driver_name + " driver cannot create it: " + gdal_reason());
        if (!crs.empty()) srs = read_spatial_reference(crs);
        layered = shapefile || has_capability(driver, GDAL_DCAP_MULTIPLE_VECTOR_LAYERS);
        layer_base = shapefile ? stem_of(path) : "";
        transactions = dataset->TestCapability(ODsCTransactions);
        keeps_fids = driver_name == "GPKG" || driver_name == "SQLite";
    }

    enum Kind { kPolygon, kOpen, kIsolated };

    // The layer features of a kind go to, created on first use.
    OGRLayer* layer(Kind kind) {
        if (!layered) kind = kPolygon;
        if (!layers[kind]) {
            static constexpr std::array<const char*, 3> kNames{"polygons", "open_curves", "isolated_points"};
            static constexpr std::array<const char*, 3> kShapefileSuffixes{"", "_open", "_isolated"};
            static constexpr std::array<OGRwkbGeometryType, 3> kTypes{wkbPolygon, wkbLineString, wkbMultiPoint};
            OGRSpatialReference* reference = srs ? &*srs : nullptr;
            if (!layered) layers[kind] = add_layer("curves", wkbUnknown, reference);
            else if (shapefile) layers[kind] = add_layer(layer_base + kShapefileSuffixes[kind], kTypes[kind], reference);
            else layers[kind] = add_layer(kNames[kind], kTypes[kind], reference);
        }
        return layers[kind];
    }

    OGRLayer* add_layer(const std::string& name, OGRwkbGeometryType type, OGRSpatialReference* reference) {
        OGRLayer* layer = quietly([&] { return dataset->CreateLayer(name.c_str(), reference, type, nullptr); });
        if (!layer) throw failure("GDAL cannot create the layer " + name + ": " + gdal_reason());
        const auto field = [&](const char* field_name, OGRFieldType field_type) {
            OGRFieldDefn definition(field_name, field_type);
            if (quietly([&] { return layer->CreateField(&definition); }) != OGRERR_NONE)
                throw failure("GDAL cannot add the field " + std::string(field_name) + ": " + gdal_reason());
        };
        field("id", OFTInteger64);
        field("kind", OFTString);
        field("points", OFTInteger64);
        field("length", OFTReal);
        field("area", OFTReal);
        field("holes", OFTInteger64);
        field("component", OFTInteger64);
        return layer;
    }

    // Writes one feature of a kind with the properties and geometry given (the feature then owns the geometry).
    void write(Kind kind, const Properties& p, OGRGeometry* geometry) {
        std::unique_ptr<OGRGeometry> owned(geometry);
        OGRLayer* target = layer(kind);
        if (transactions && pending == 0 && dataset->StartTransaction() != OGRERR_NONE)
            throw failure("GDAL cannot start a transaction: " + gdal_reason());
        OGRFeature feature(target->GetLayerDefn());
        if (keeps_fids) feature.SetFID(static_cast<GIntBig>(p.id));
        feature.SetField("id", static_cast<GIntBig>(p.id));
        feature.SetField("kind", std::string(p.kind).c_str());
        feature.SetField("points", static_cast<GIntBig>(p.points));
        feature.SetField("length", p.length);
        feature.SetField("area", p.area);
        if (p.holes) feature.SetField("holes", static_cast<GIntBig>(*p.holes));
        if (p.component) feature.SetField("component", static_cast<GIntBig>(*p.component));
        feature.SetGeometryDirectly(owned.release());
        if (quietly([&] { return target->CreateFeature(&feature); }) != OGRERR_NONE)
            throw failure("GDAL cannot write a feature: " + gdal_reason());
        if (transactions && ++pending == kFeaturesPerTransaction) end_transaction();
    }

    void end_transaction() {
        if (pending == 0) return;
        pending = 0;
        if (quietly([&] { return dataset->CommitTransaction(); }) != OGRERR_NONE)
            throw failure("GDAL cannot commit a transaction: " + gdal_reason());
    }

    // Closes the dataset, with every layer (empty ones too); GDAL's failures while flushing are reported.
    void close() {
        for (Kind kind : {kPolygon, kOpen, kIsolated}) layer(kind);
        end_transaction();
        CPLErrorReset();
        quietly([&] {
            GDALClose(dataset);
            return 0;
        });
        dataset = nullptr;
        if (CPLGetLastErrorType() >= CE_Failure) throw failure("GDAL failed to finish it: " + gdal_reason());
    }

    // Copies the finished scratch files onto the output path(s).
    void put_in_place() {
        if (!shapefile) {
            AtomicFile out(path, false, spool_dir);
            return copy_into(dataset_path, out);
        }
        std::vector<fs::path> files;
        for (const auto& entry : fs::directory_iterator(scratch)) files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        const fs::path folder = fs::path(path).parent_path();
        for (const fs::path& file : files) {
            const bool main_file = file.filename() == fs::path(path).filename();
            AtomicFile out(main_file ? path : (folder / file.filename()).string());
            if (out.direct()) throw failure("a Shapefile is several files; -o must name a .shp file in a folder");
            copy_into(file.string(), out);
        }
    }

    ~Impl() {
        if (dataset) quietly([&] {
                GDALClose(dataset);
                return 0;
            });
        std::error_code ignored;
        if (!scratch.empty()) fs::remove_all(scratch, ignored);
    }
};

OgrOutput::OgrOutput(std::string path, std::string driver, const std::string& crs, const std::string& spool_dir)
    : impl_(std::make_unique<Impl>()) {
    impl_->path = std::move(path);
    impl_->driver_name = std::move(driver);
    impl_->spool_dir = spool_dir;
    impl_->shapefile = impl_->driver_name == "ESRI Shapefile";
    if (impl_->driver_name.empty()) throw impl_->failure("no OGR driver named for it (--format ogr:DRIVER)");
    GDALDriver* writer = vector_writer(impl_->driver_name);
    if (!writer) throw impl_->failure("GDAL has no driver \"" + impl_->driver_name + "\" that writes vector data");
    if (impl_->shapefile && (impl_->path == "-" || impl_->path.starts_with("/dev/")))
        throw impl_->failure("a Shapefile is several files; -o must name a .shp file in a folder");
    check_output(impl_->path);
    impl_->create(writer, crs);
}

OgrOutput::~OgrOutput() = default;

int OgrOutput::passes() const { return impl_->layered ? 2 : 1; }

void OgrOutput::add_shape(const Polygon& shape, std::span<const Point> points, const Curves& curves, std::size_t id) {
    const Properties p = shape_properties(shape, points, curves, id);
    if (curves.info[shape.outer].kind == CurveKind::open) {
        auto* line = new OGRLineString;
        for (PointId v : curves.vertices(shape.outer)) line->addPoint(points[v].x, points[v].y);
        return impl_->write(Impl::kOpen, p, line);
    }
    std::vector<std::span<const PointId>> rings{curves.vertices(shape.outer)};
    for (std::size_t hole : shape.holes) rings.push_back(curves.vertices(hole));
    impl_->write(Impl::kPolygon, p, polygon_of(rings, points));
}

void OgrOutput::add_face(const Face& face, std::span<const Point> points, std::size_t id) {
    std::vector<std::span<const PointId>> rings{face.shell};
    for (const std::vector<PointId>& hole : face.holes) rings.push_back(hole);
    impl_->write(Impl::kPolygon, face_properties(face, points, id), polygon_of(rings, points));
}

void OgrOutput::add_points(std::string_view kind, std::size_t id, std::size_t count, const PointBatches& batches) {
    auto* multipoint = new OGRMultiPoint;
    batches([&](std::span<const Point> batch) {
        for (const Point& q : batch) multipoint->addGeometryDirectly(new OGRPoint(q.x, q.y));
    });
    impl_->write(Impl::kIsolated, Properties{kind, id, count, 0.0, 0.0, std::nullopt, std::nullopt}, multipoint);
}

void OgrOutput::commit() {
    impl_->close();
    impl_->put_in_place();
}

}  // namespace detail
}  // namespace peel::io
