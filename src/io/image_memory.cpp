#include "io/image_memory.h"

#include "io/png_write.h"

namespace j4d {

std::vector<unsigned char> encodePng(const Image& img, PngCompression compression) {
    return detail::encodePngRgb8(img.width, img.height, compression,
                                 [&img](int y, uint8_t* out) { toSrgb8Row(img, y, out); });
}

}  // namespace j4d
