// The .png output in a build without libpng: every use says what is missing.
#include "peel/io/error.hpp"
#include "write/raster.hpp"

namespace peel::io {

bool png_available() { return false; }

namespace detail {

void encode_png(AtomicFile& out, const Raster&) { throw IoError(out.path(), 0, kWithoutPng); }

}  // namespace detail
}  // namespace peel::io
