// One entry point for every input format: the reader is picked per file.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::io {

// The name standard input ("-") is read and reported under once set aside.
inline constexpr std::string_view kStandardInputName = "<stdin>";

// Sets standard input aside, to be read like a file under kStandardInputName:
// a regular file (peel < file) is read where it is; a pipe or a terminal is
// first copied to an unnamed scratch file in scratch_dir (TMPDIR, else /tmp),
// so that every reader, the streaming one included, may read it twice.
// Throws IoError (a full scratch disk included). Later calls do nothing.
void set_aside_standard_input(const std::string& scratch_dir = {});

// Point file formats peel reads.
enum class InputFormat { text, ply, las, npy };

// The format of a file from its first bytes ("ply\n", "LASF", "\x93NUMPY"), else its extension, else text.
InputFormat detect_input_format(std::string_view head, std::string_view path);

// The canonical name of an input format ("text", "ply", "las", "npy").
std::string_view input_format_name(InputFormat f);

// Reads one point file of any supported format. Throws IoError naming the file.
std::vector<Point> read_point_file(const std::string& path);

// Reads several files in order into one point list (ids continue across files);
// progress, if set, is called with the fraction of input bytes read after each file.
std::vector<Point> read_points(const std::vector<std::string>& paths,
                               const std::function<void(double)>& progress = {});

}  // namespace peel::io
