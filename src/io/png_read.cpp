#include "io/png_read.h"

#include "io/image_io.h"

#include <cstring>
#include <fmt/format.h>
#include <png.h>

namespace j4d::detail {

bool isPngSignature(const void* head, size_t n) {
    return n >= 8 && png_sig_cmp(static_cast<png_const_bytep>(head), 0, 8) == 0;
}

const char* pngChunkProblem(const std::string& bytes) {
    size_t at = 8;  // past the signature
    while (at + 8 <= bytes.size()) {
        const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + at);
        const size_t length = size_t(p[0]) << 24 | size_t(p[1]) << 16 | size_t(p[2]) << 8 | size_t(p[3]);
        if (length > bytes.size() - at - 8) return "a chunk runs past the end of the file (truncated or damaged)";
        if (std::memcmp(p + 4, "IEND", 4) == 0) return nullptr;
        at += 12 + length;  // length, type, data, CRC
    }
    return nullptr;  // too short for another chunk: libpng says what is missing
}

PngRgb8 decodePngRgb8(const std::string& bytes, int expectW, int expectH) {
    PngRgb8 out;
    if (isPngSignature(bytes.data(), bytes.size())) {
        if (const char* why = pngChunkProblem(bytes)) {
            out.decoded = true;
            out.error = why;
            return out;
        }
    }
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
        out.decoded = true;
        out.error = image.message[0] ? image.message : "not a PNG file";
        return out;
    }
    struct Free {
        png_image* p;
        ~Free() { png_image_free(p); }
    } release{&image};
    if (image.format & PNG_FORMAT_FLAG_LINEAR) return out;  // 16 bits a channel: OpenImageIO's
    out.decoded = true;
    out.width = int(image.width);
    out.height = int(image.height);
    if (expectW > 0 && (out.width != expectW || out.height != expectH)) {
        out.error = frameSizeProblem(out.width, out.height, expectW, expectH);
        return out;
    }
    // RGBA, then the alpha dropped: 8-bit sRGB output is not premultiplied, so the colours are
    // the file's own (as OpenImageIO reads them).
    image.format = PNG_FORMAT_RGBA;
    std::vector<uint8_t> rgba(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr)) {
        out.error = image.message[0] ? image.message : "cannot decode the pixels";
        return out;
    }
    const size_t n = size_t(out.width) * size_t(out.height);
    out.rgb.resize(n * 3);
    for (size_t i = 0; i < n; ++i) std::memcpy(&out.rgb[i * 3], &rgba[i * 4], 3);
    return out;
}

}  // namespace j4d::detail
