#pragma once
// 8-bit RGB PNG encoding with libpng, in the executable: a still or a frame sequence written as
// PNG then needs no OpenImageIO (whose module costs some 0.35 s of CPU to load, io/modules.h).
// Private to src/io.

#include <cstdint>
#include <vector>

namespace j4d::detail {

/// `rgb` (width x height, rows top to bottom, 3 bytes a pixel) as a PNG in memory, at zlib level
/// `compression` (0-9: 0 stores the rows) with libpng's adaptive filters, or as
/// PNG_FILE_COMPRESSION (io/image_memory.h) says; tagged sRGB (with the matching gAMA and cHRM)
/// and Software "julia4d VERSION". Throws RuntimeError if libpng fails.
std::vector<unsigned char> encodePngRgb8(const uint8_t* rgb, int width, int height, int compression);

}  // namespace j4d::detail
