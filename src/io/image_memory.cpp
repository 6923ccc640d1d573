#include "io/image_memory.h"

#include "io/png_write.h"

namespace j4d {

std::vector<unsigned char> encodePng(const Image& img, int compression) {
    thread_local std::vector<unsigned char> bytes;  // kept: frame loops write one after another
    toSrgb8(img, bytes);
    return detail::encodePngRgb8(bytes.data(), img.width, img.height, compression);
}

}  // namespace j4d
