// The Python module `peel`: reconstruct NumPy point arrays with the CLI's
// options, readers and writers. The keyword arguments are the CLI's
// `peel reconstruct` options of Scope::engine (tools/peel/options.cpp): names,
// defaults, parsing, messages and the docstring come from that one table.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <unistd.h>
#include <vector>

#include "options.hpp"
#include "peel/evaluate/metrics.hpp"
#include "peel/generate/scenes.hpp"
#include "peel/io/error.hpp"
#include "peel/io/read_points.hpp"
#include "peel/io/writers.hpp"
#include "peel/reconstruct.hpp"
#include "report.hpp"

namespace py = pybind11;

namespace peel::python {
namespace {

// The Python keyword of a CLI option: --tile-points is tile_points, and a
// --no-X flag is the keyword X=bool (--no-refine: refine=False).
template <class Args>
std::string keyword_of(const cli::OptionSpec<Args>& spec) {
    std::string name(spec.name.substr(2));
    if (spec.value_name.empty() && name.starts_with("no-")) name.erase(0, 3);
    for (char& c : name) c = c == '-' ? '_' : c;
    return name;
}

// The option of a command's table a Python call takes by this keyword: the
// engine's (the files, the terminal and the streaming path are the CLI's,
// writing is Result.write's); null when there is none.
template <class Args>
const cli::OptionSpec<Args>* python_option(const std::vector<cli::OptionSpec<Args>>& table, const std::string& keyword) {
    for (const auto& spec : table)
        if (spec.scope == cli::Scope::engine && keyword_of(spec) == keyword) return &spec;
    return nullptr;
}

// A function's docstring: every keyword of the table with its default.
template <class Args>
std::string keywords_doc(const std::vector<cli::OptionSpec<Args>>& table, const std::string& function,
                         const std::string& command) {
    const Args defaults;
    std::string doc = function + "(points, *";
    for (const auto& spec : table) {
        if (spec.scope != cli::Scope::engine) continue;
        doc += ", " + keyword_of(spec) + "=";
        const std::string shown = spec.show(defaults);
        if (spec.value_name.empty()) doc += spec.name.starts_with("--no-") ? "True" : "False";  // flags: not given
        else doc += shown == "off" ? "None" : shown;
    }
    return doc + "): the options of `peel " + command + "`";
}

// The command's arguments the keywords ask for, through its option table.
template <class Args>
Args keyword_args(const std::vector<cli::OptionSpec<Args>>& table, const py::kwargs& kwargs,
                  const std::string& function) {
    Args args;
    for (const auto& [key, value] : kwargs) {
        const std::string keyword = py::cast<std::string>(key);
        const auto* spec = python_option(table, keyword);
        if (spec == nullptr) throw py::type_error(function + "() got an unexpected keyword argument '" + keyword + "'");
        if (value.is_none()) continue;
        if (!spec->value_name.empty()) {
            spec->set(args, py::cast<std::string>(py::str(value)));
            continue;
        }
        // A flag: X=True sets it; a --no-X flag is set by X=False.
        const bool negated = spec->name.starts_with("--no-");
        if (py::cast<bool>(value) != negated) spec->set(args, "");
    }
    return args;
}

// The points of a NumPy array: the array's own memory for a C-contiguous float64
// (N, 2) array, else a float64 copy of its first two columns.
struct InputPoints {
    py::array array;              // what the caller gave (kept alive)
    std::vector<Point> copy;      // when it could not be read in place
    std::span<const Point> view;  // the points either way
    bool shared = false;
};

InputPoints input_points(const py::object& object) {
    InputPoints in;
    in.array = py::array::ensure(object);
    if (!in.array) throw py::value_error("points: expected an (N, 2) or (N, 3) array of numbers");
    if (in.array.ndim() != 2 || (in.array.shape(1) != 2 && in.array.shape(1) != 3))
        throw py::value_error("points: expected shape (N, 2) or (N, 3), got " +
                              std::string(py::str(in.array.attr("shape"))));
    const auto c_double = py::array::c_style | py::array::forcecast;
    if (in.array.dtype().is(py::dtype::of<double>()) && in.array.shape(1) == 2 &&
        (in.array.flags() & py::array::c_style)) {
        in.view = {static_cast<const Point*>(in.array.data()), static_cast<std::size_t>(in.array.shape(0))};
        in.shared = true;
        return in;
    }
    if (in.array.dtype().kind() != 'f' && in.array.dtype().kind() != 'i' && in.array.dtype().kind() != 'u')
        throw py::value_error("points: expected a float or integer array, got dtype " +
                              std::string(py::str(in.array.dtype())));
    const py::array_t<double, c_double> doubles(in.array);
    const auto rows = static_cast<std::size_t>(doubles.shape(0)), cols = static_cast<std::size_t>(doubles.shape(1));
    in.copy.resize(rows);
    const double* data = doubles.data();
    for (std::size_t i = 0; i < rows; ++i) in.copy[i] = {data[i * cols], data[i * cols + 1]};
    in.view = in.copy;
    return in;
}

// An (n, 2) int64 array of edges.
py::array_t<std::int64_t> edge_array(std::span<const Edge> edges) {
    py::array_t<std::int64_t> out({static_cast<py::ssize_t>(edges.size()), py::ssize_t{2}});
    auto view = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < edges.size(); ++i) {
        view(i, 0) = edges[i].a;
        view(i, 1) = edges[i].b;
    }
    return out;
}

// An int64 array of ids.
py::array_t<std::int64_t> id_array(std::span<const PointId> ids) {
    py::array_t<std::int64_t> out(static_cast<py::ssize_t>(ids.size()));
    auto view = out.mutable_unchecked<1>();
    for (std::size_t i = 0; i < ids.size(); ++i) view(i) = ids[i];
    return out;
}

// A scratch file name in TMPDIR (else /tmp), removed with the object.
class ScratchPath {
public:
    explicit ScratchPath(const std::string& extension) {
        const char* dir = std::getenv("TMPDIR");
        std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/peel-python-XXXXXX";
        std::vector<char> name(pattern.begin(), pattern.end());
        name.push_back('\0');
        const int fd = ::mkstemp(name.data());
        if (fd < 0) throw py::error_already_set();
        ::close(fd);
        base_ = name.data();
        path_ = base_ + extension;
    }
    ~ScratchPath() {
        std::error_code ignored;
        std::filesystem::remove(base_, ignored);
        std::filesystem::remove(path_, ignored);
    }
    const std::string& path() const { return path_; }

private:
    std::string base_, path_;
};

// The whole content of a file.
std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// A reconstruction with the points it was made from.
class Result {
public:
    Result(InputPoints points, cli::ReconstructArgs args, Reconstruction r)
        : points_(std::move(points)), args_(std::move(args)), r_(std::move(r)) {}

    py::array_t<std::int64_t> edges() const { return edge_array(r_.edges); }
    py::array_t<std::int64_t> isolated() const { return id_array(r_.isolated); }
    py::object points() const {
        if (points_.shared) return points_.array;
        py::array_t<double> out({static_cast<py::ssize_t>(points_.copy.size()), py::ssize_t{2}});
        std::copy_n(reinterpret_cast<const double*>(points_.copy.data()), 2 * points_.copy.size(), out.mutable_data());
        return out;
    }

    // Every curve: id, kind (closed, open or loop), ids, depth and parent (closed
    // curves; None for open ones and the outermost), component.
    py::list curves() const {
        py::list out;
        for (std::size_t c = 0; c < r_.curves.size(); ++c) {
            const CurveInfo& info = r_.curves.info[c];
            py::dict curve;
            curve["id"] = c;
            curve["kind"] = info.kind == CurveKind::closed ? "closed" : is_loop(r_.curves, c) ? "loop" : "open";
            curve["ids"] = id_array(r_.curves.vertices(c));
            curve["depth"] = info.kind == CurveKind::closed ? py::object(py::int_(info.depth)) : py::object(py::none());
            curve["parent"] = info.parent >= 0 ? py::object(py::int_(info.parent)) : py::object(py::none());
            curve["component"] = info.component;
            out.append(curve);
        }
        return out;
    }

    // The faces through junctions (ϑ): id (as in the GeoJSON), shell, holes, component.
    py::list faces() const {
        py::list out;
        for (std::size_t k = 0; k < r_.faces.size(); ++k) {
            const Face& face = r_.faces[k];
            py::dict entry;
            entry["id"] = r_.curves.size() + r_.isolated.size() + k;
            entry["shell"] = id_array(face.shell);
            py::list holes;
            for (const std::vector<PointId>& hole : face.holes) holes.append(id_array(hole));
            entry["holes"] = holes;
            entry["component"] = face.component;
            out.append(entry);
        }
        return out;
    }

    py::array_t<std::int64_t> junctions() const { return id_array(r_.junctions); }

    // The report's counts and seconds, as `peel reconstruct --report` writes them.
    py::dict stats() const {
        const py::module_ json = py::module_::import("json");
        const py::dict report = json.attr("loads")(cli::report_json(args_, r_.stats));
        py::dict out;
        for (const char* key : {"counts", "noise_and_crossings", "seconds"}) out[key] = report[key];
        return out;
    }

    // Writes the result as the CLI does; the format from the extension or `format`.
    void write(const std::string& path, const std::string& format, const std::string& crs, const std::string& size,
               const std::string& svg_points) const {
        io::WriteOptions options;
        if (!size.empty()) std::tie(options.width, options.height) = io::parse_picture_size(size);
        if (svg_points == "all") options.svg_points = io::SvgPoints::all;
        else if (svg_points == "none") options.svg_points = io::SvgPoints::none;
        else if (!svg_points.empty() && svg_points != "sample")
            throw py::value_error("svg_points: all, sample or none, got \"" + svg_points + "\"");
        io::Format f;
        if (!format.empty()) {
            const auto parsed = io::parse_format(format);
            if (!parsed) throw py::value_error("format: unknown format \"" + format + "\"");
            f = *parsed;
        } else if (const auto from_path = io::format_from_path(path)) {
            f = *from_path;
        } else {
            throw py::value_error("cannot tell the format of \"" + path + "\" from its extension; give format=");
        }
        options.ogr_driver = io::ogr_driver(f, format);
        options.crs = crs;
        py::gil_scoped_release released;
        io::write_result(path, f, points_.view, r_, options);
    }

    // The GeoJSON text `peel reconstruct -o out.geojson` writes.
    std::string to_geojson() const {
        const ScratchPath scratch(".geojson");
        write(scratch.path(), "geojson", "", "", "");
        return slurp(scratch.path());
    }

    py::object geo_interface() const { return py::module_::import("json").attr("loads")(to_geojson()); }

    std::string repr() const {
        return "<peel.Result: " + std::to_string(r_.stats.edges.output) + " edges, " +
               std::to_string(r_.stats.curves.closed) + " closed and " + std::to_string(r_.stats.curves.open) +
               " open curves, " + std::to_string(r_.stats.curves.isolated_points) + " isolated points>";
    }

private:
    InputPoints points_;
    cli::ReconstructArgs args_;
    Reconstruction r_;
};

// Reconstructs the points with the CLI's options, the GIL released; Ctrl-C stops it between tiles.
std::unique_ptr<Result> reconstruct(const py::object& points, const py::kwargs& kwargs) {
    cli::ReconstructArgs args = keyword_args(cli::reconstruct_options(), kwargs, "reconstruct");
    args.inputs = {"<array>"};  // what the report names as its input
    InputPoints in = input_points(points);
    Options options = args.engine;
    options.progress = [](double) {
        py::gil_scoped_acquire held;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    };
    Reconstruction r;
    {
        py::gil_scoped_release released;
        r = peel::reconstruct(in.view, options);
    }
    return std::make_unique<Result>(std::move(in), std::move(args), std::move(r));
}

// `peel simplify` as a dict: the centres, removed and duplicate ids, the μ used and why.
py::dict simplify(const py::object& points, const py::kwargs& kwargs) {
    const cli::SimplifyArgs args = keyword_args(cli::simplify_options(), kwargs, "simplify");
    if (!args.engine.mu.on()) throw py::value_error("simplify() needs mu (a distance, \"Nx\" or \"auto\")");
    const InputPoints in = input_points(points);
    Simplification s;
    {
        py::gil_scoped_release released;
        s = peel::simplify(in.view, args.engine);
    }
    py::dict out;
    out["centres"] = id_array(s.centres);
    out["removed"] = id_array(s.removed);
    out["duplicates"] = id_array(s.duplicates);
    out["mu"] = s.mu;
    out["mu_choice"] = s.mu_choice;
    return out;
}

// The points of files through the CLI's readers (text, PLY, LAS, NPY), as an (N, 2) float64 array.
py::array_t<double> read_points(const py::object& paths) {
    std::vector<std::string> files;
    if (py::isinstance<py::str>(paths) || py::hasattr(paths, "__fspath__"))
        files.push_back(py::cast<std::string>(py::module_::import("os").attr("fspath")(paths)));
    else
        for (const py::handle& p : paths) files.push_back(py::cast<std::string>(py::module_::import("os").attr("fspath")(p)));
    std::vector<Point> points;
    {
        py::gil_scoped_release released;
        points = io::read_points(files);
    }
    py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
    std::copy_n(reinterpret_cast<const double*>(points.data()), 2 * points.size(), out.mutable_data());
    return out;
}

// A generated scene: (points, truth edges), as `peel generate` writes them.
py::tuple generate(const std::string& scene, std::size_t points, std::uint64_t seed, double noise, double outliers) {
    generate::Scene s;
    {
        py::gil_scoped_release released;
        s = generate::generate_scene({scene, points, seed, noise, outliers});
    }
    py::array_t<double> xy({static_cast<py::ssize_t>(s.points.size()), py::ssize_t{2}});
    std::copy_n(reinterpret_cast<const double*>(s.points.data()), 2 * s.points.size(), xy.mutable_data());
    return py::make_tuple(xy, edge_array(s.truth));
}

// Edges from an (M, 2) integer array.
std::vector<Edge> edges_of(const py::object& object, const char* what) {
    const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> a(py::array::ensure(object));
    if (a.ndim() != 2 || a.shape(1) != 2) throw py::value_error(std::string(what) + ": expected an (M, 2) array of ids");
    std::vector<Edge> edges(static_cast<std::size_t>(a.shape(0)));
    for (std::size_t i = 0; i < edges.size(); ++i) {
        const std::int64_t x = a.data()[2 * i];
        const std::int64_t y = a.data()[2 * i + 1];
        if (x < 0 || y < 0 || x > 0xffffffffLL || y > 0xffffffffLL) throw py::value_error(std::string(what) + ": negative or too large id");
        edges[i] = make_edge(static_cast<PointId>(x), static_cast<PointId>(y));
    }
    return edges;
}

// `peel evaluate --json` as a dict.
py::dict evaluate(const py::object& points, const py::object& truth, const py::object& result) {
    const InputPoints in = input_points(points);
    const std::vector<Edge> t = edges_of(truth, "truth"), e = edges_of(result, "result");
    for (const auto* list : {&t, &e})
        for (const Edge& edge : *list)
            if (edge.b >= in.view.size()) throw py::value_error("an edge refers to a point id beyond the points");
    evaluate::Evaluation ev;
    {
        py::gil_scoped_release released;
        ev = evaluate::score(in.view, t, e);
    }
    const auto topology = [](const evaluate::Topology& x) {
        py::dict d;
        d["components"] = x.components;
        d["closed"] = x.closed;
        d["open"] = x.open;
        d["holes"] = x.holes;
        d["junctions"] = x.junctions;
        d["crossings"] = x.crossings;
        return d;
    };
    py::dict edges, distance, topo, out;
    edges["truth"] = ev.edges.truth;
    edges["result"] = ev.edges.result;
    edges["matched"] = ev.edges.matched;
    edges["precision"] = ev.edges.precision;
    edges["recall"] = ev.edges.recall;
    edges["f1"] = ev.edges.f1;
    distance["hausdorff"] = ev.distance.hausdorff;
    distance["rms"] = ev.distance.rms;
    distance["spacing"] = ev.distance.spacing;
    distance["median_truth_edge"] = ev.distance.median_truth_edge;
    topo["truth"] = topology(ev.truth);
    topo["result"] = topology(ev.result);
    out["edges"] = edges;
    out["distance"] = distance;
    out["topology"] = topo;
    return out;
}

}  // namespace
}  // namespace peel::python

PYBIND11_MODULE(peel, m) {
    using namespace peel::python;
    m.doc() = "Curve reconstruction from planar point clouds (Peeling the Longest): the peel engine over NumPy.";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const peel::FileError& e) {  // io::IoError among them
            PyErr_SetString(PyExc_OSError, e.what());
        } catch (const peel::InvalidOption& e) {  // peel::cli::UsageError among them
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const peel::TooManyPoints& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });
    py::class_<Result>(m, "Result", "A reconstruction: edges, curves, isolated points and the run's report.")
        .def_property_readonly("edges", &Result::edges, "(M, 2) int64: the output edges, as the CLI's .edges")
        .def_property_readonly("curves", &Result::curves, "list of dicts: id, kind, ids, depth, parent, component")
        .def_property_readonly("faces", &Result::faces, "list of dicts: id, shell, holes, component (faces through junctions)")
        .def_property_readonly("junctions", &Result::junctions, "int64 ids of the vertices of degree 3 or more")
        .def_property_readonly("isolated", &Result::isolated, "int64 ids of the isolated points")
        .def_property_readonly("points", &Result::points, "the input points (the caller's array when read in place)")
        .def_property_readonly("stats", &Result::stats, "the report's counts, noise_and_crossings and seconds")
        .def_property_readonly("__geo_interface__", &Result::geo_interface, "the GeoJSON FeatureCollection as a dict")
        .def("to_geojson", &Result::to_geojson, "the GeoJSON text the CLI writes")
        .def("write", &Result::write, py::arg("path"), py::arg("format") = "", py::arg("crs") = "",
             py::arg("size") = "", py::arg("svg_points") = "",
             "writes the result as the CLI does (format from the extension or format=; size=\"WxH\" for .png, "
             "svg_points= all, sample or none for .svg and .png)")
        .def("__repr__", &Result::repr);
    // pybind11 keeps the docstrings' pointers.
    static const std::string reconstruct_doc = keywords_doc(peel::cli::reconstruct_options(), "reconstruct", "reconstruct");
    m.def("reconstruct", &reconstruct, py::arg("points"), reconstruct_doc.c_str());
    static const std::string simplify_doc = keywords_doc(peel::cli::simplify_options(), "simplify", "simplify") +
                                            ": dict of centres, removed and duplicates (int64 ids), mu and mu_choice";
    m.def("simplify", &simplify, py::arg("points"), simplify_doc.c_str());
    m.def("read_points", &read_points, py::arg("paths"), "the points of one file or a list of files, (N, 2) float64");
    const peel::cli::GenerateArgs generated;  // `peel generate`'s defaults, declared once there
    m.def("generate", &generate, py::arg("scene"), py::arg("points") = generated.points,
          py::arg("seed") = generated.seed, py::arg("noise") = generated.noise, py::arg("outliers") = generated.outliers,
          "(points, truth edges) of a generated scene");
    m.def("evaluate", &evaluate, py::arg("points"), py::arg("truth"), py::arg("result"),
          "`peel evaluate --json` as a dict");
}
