// Format detection and the multi-file entry point.
#include "peel/io/read_points.hpp"

#include <cctype>

#include "peel/io/las_reader.hpp"
#include "peel/io/npy_reader.hpp"
#include "peel/io/ply_reader.hpp"
#include "peel/io/text_reader.hpp"
#include "read/file_data.hpp"

namespace peel::io {
namespace {

// The lower-case extension of a path's last component, without the dot ("" if none).
std::string extension_of(std::string_view path) {
    const std::size_t slash = path.find_last_of('/');
    const std::string_view name = slash == std::string_view::npos ? path : path.substr(slash + 1);
    const std::size_t dot = name.find_last_of('.');
    if (dot == std::string_view::npos || dot == 0) return "";
    std::string ext(name.substr(dot + 1));
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// Parses data in format f.
std::vector<Point> parse_as(InputFormat f, std::string_view data, const std::string& name) {
    switch (f) {
        case InputFormat::ply: return parse_ply_points(data, name);
        case InputFormat::las: return parse_las_points(data, name);
        case InputFormat::npy: return parse_npy_points(data, name);
        case InputFormat::text: break;
    }
    return parse_text_points(data, name);
}

}  // namespace

// Magic bytes win over the extension; .laz goes to the LAS reader, which refuses it.
InputFormat detect_input_format(std::string_view head, std::string_view path) {
    if (head.starts_with("ply\n") || head.starts_with("ply\r\n")) return InputFormat::ply;
    if (head.starts_with("LASF")) return InputFormat::las;
    if (head.starts_with("\x93NUMPY")) return InputFormat::npy;
    const std::string ext = extension_of(path);
    if (ext == "ply") return InputFormat::ply;
    if (ext == "las" || ext == "laz") return InputFormat::las;
    if (ext == "npy") return InputFormat::npy;
    return InputFormat::text;
}

// Names as in the README's input table.
std::string_view input_format_name(InputFormat f) {
    switch (f) {
        case InputFormat::ply: return "ply";
        case InputFormat::las: return "las";
        case InputFormat::npy: return "npy";
        case InputFormat::text: break;
    }
    return "text";
}

// Maps the file once, detects its format from the mapped bytes and parses it.
std::vector<Point> read_point_file(const std::string& path) {
    const detail::FileData file(path);
    const std::string_view data = file.bytes();
    return parse_as(detect_input_format(data.substr(0, 8), path), data, path);
}

// Reads the files one after another, appending; sizes weight the progress.
std::vector<Point> read_points(const std::vector<std::string>& paths, const std::function<void(double)>& progress) {
    std::vector<std::uint64_t> sizes;
    std::uint64_t total = 0;
    for (const std::string& path : paths) total += sizes.emplace_back(detail::regular_file_size(path));
    std::vector<Point> points;
    std::uint64_t done = 0;
    for (std::size_t i = 0; i < paths.size(); ++i) {
        std::vector<Point> more = read_point_file(paths[i]);
        if (points.empty()) points = std::move(more);
        else points.insert(points.end(), more.begin(), more.end());
        done += sizes[i];
        if (progress) progress(total ? static_cast<double>(done) / static_cast<double>(total)
                                     : static_cast<double>(i + 1) / static_cast<double>(paths.size()));
    }
    return points;
}

}  // namespace peel::io
