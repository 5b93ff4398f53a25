// The .png encoding through libpng: an 8-bit palette image, written row by row
// into the AtomicFile by a custom write function (so the temporary, the rename,
// FIFOs and devices work as for every other output), zlib level 1 and no
// filter (a picture of flat areas: speed matters more than the last bytes).
#include <png.h>

#include <csetjmp>
#include <exception>
#include <string>
#include <vector>

#include "peel/io/error.hpp"
#include "write/raster.hpp"

namespace peel::io {

bool png_available() { return true; }

namespace detail {
namespace {

// What the callbacks share: the file, the first write error, libpng's message.
struct Sink {
    AtomicFile* file = nullptr;
    std::exception_ptr error;
    std::string message;
};

// No C++ exception crosses libpng's C frames: errors are kept here and libpng
// is left by its longjmp, out of frames that hold nothing to destroy.
void on_write(png_structp png, png_bytep data, png_size_t length) {
    auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
    bool failed = false;
    try {
        sink->file->write(std::string_view(reinterpret_cast<const char*>(data), length));
    } catch (...) {
        sink->error = std::current_exception();
        failed = true;
    }
    if (failed) png_error(png, "write failed");
}

void on_flush(png_structp) {}

void on_error(png_structp png, png_const_charp message) {
    auto* sink = static_cast<Sink*>(png_get_error_ptr(png));
    sink->message = message ? message : "libpng error";
    png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// The header, the rows and the end; false when libpng gave up (the reason in sink).
bool encode(png_structp png, png_infop info, const Raster& raster, const png_color* palette, int colours,
            png_bytep row) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_IHDR(png, info, raster.width(), raster.height(), 8, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_PLTE(png, info, palette, colours);
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_write_info(png, info);
    for (unsigned y = 0; y < raster.height(); ++y) {
        raster.row(y, row);
        png_write_row(png, row);
    }
    png_write_end(png, info);
    return true;
}

}  // namespace

void encode_png(AtomicFile& out, const Raster& raster) {
    Sink sink;
    sink.file = &out;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
    if (!png) throw IoError(out.path(), 0, "cannot start libpng");
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        throw IoError(out.path(), 0, "cannot start libpng");
    }
    png_set_write_fn(png, &sink, on_write, on_flush);
    std::vector<png_color> palette;
    for (const auto& c : png_palette()) palette.push_back(png_color{c[0], c[1], c[2]});
    std::vector<png_byte> row(raster.width());
    const bool done = encode(png, info, raster, palette.data(), static_cast<int>(palette.size()), row.data());
    png_destroy_write_struct(&png, &info);
    if (sink.error) std::rethrow_exception(sink.error);
    if (!done) throw IoError(out.path(), 0, "cannot encode the PNG: " + sink.message);
}

}  // namespace detail
}  // namespace peel::io
