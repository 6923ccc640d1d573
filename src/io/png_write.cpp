#include "io/png_write.h"

#include <png.h>
#include <zlib.h>

#include <string>

#include "core/error.h"
#include "io/image_memory.h"

namespace j4d::detail {

namespace {

/// libpng's output goes to a buffer reserved beforehand, so that a write never allocates (an
/// exception must not cross libpng's C frames; a full buffer is a libpng error instead).
template <class Bytes>
void appendBytes(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
    if (out->capacity() - out->size() < length) png_error(png, "the encoded image outgrew its buffer");
    out->insert(out->end(), data, data + length);
}

void noFlush(png_structp) {}

template <class Bytes>
void encodeInto(Bytes& out, int width, int height, PngCompression compression,
                const std::function<void(int y, uint8_t* out)>& row) {
    out.clear();
    // Stored rows with a filter byte each, deflate's stored-block overhead (5 bytes in 16 KB) and
    // the chunks around them: even incompressible pixels fit.
    const size_t raw = (size_t(width) * 3 + 1) * size_t(height);
    out.reserve(raw + raw / 1000 + 65536);
    thread_local std::vector<uint8_t> line;  // kept: frame loops write one after another
    line.resize(size_t(width) * 3);
    static const std::string software = "julia4d " JULIA4D_VERSION;
    png_text text{};
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = const_cast<char*>("Software");
    text.text = const_cast<char*>(software.c_str());

    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (!png) throw RuntimeError("cannot start libpng's encoder");
    png_infop info = png_create_info_struct(png);
    // Only plain data lives between here and the longjmp back: libpng's errors land here.
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw RuntimeError("libpng could not encode a " + std::to_string(width) + "x" + std::to_string(height) +
                           " image");
    }
    png_set_write_fn(png, &out, appendBytes<Bytes>, noFlush);
    png_set_compression_level(png, compression.level);
    if (compression.runLength) {
        // Z_RLE looks for matches only one byte back (any level but 0 runs the same code).
        png_set_compression_strategy(png, Z_RLE);
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    } else if (compression.level == 0) {
        // Level 0 stores the rows: filtering them would only cost time.
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    }
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_set_text(png, info, &text, 1);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) {
        row(y, line.data());
        png_write_row(png, line.data());
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
}

}  // namespace

std::vector<unsigned char> encodePngRgb8(int width, int height, PngCompression compression,
                                         const std::function<void(int y, uint8_t* out)>& row) {
    std::vector<unsigned char> out;
    encodeInto(out, width, height, compression, row);
    return out;
}

void encodePngRgb8(HugeBytes& out, int width, int height, PngCompression compression,
                   const std::function<void(int y, uint8_t* out)>& row) {
    encodeInto(out, width, height, compression, row);
}

}  // namespace j4d::detail
