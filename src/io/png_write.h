#pragma once
// 8-bit RGB PNG encoding with libpng, in the executable: a still or a frame sequence written as
// PNG then needs no OpenImageIO (whose module costs some 0.35 s of CPU to load, io/modules.h).
// Private to src/io.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/huge_pages.h"
#include "io/image_memory.h"

namespace j4d::detail {

/// A PNG in memory of width x height 8-bit RGB pixels whose row y (3 x width bytes, rows top to
/// bottom) `row(y, out)` writes into out, one row after another (no whole-frame copy is made),
/// compressed as `compression` (io/image_memory.h) says; tagged sRGB (with the matching gAMA and
/// cHRM) and Software "julia4d VERSION". `row` must not throw. Throws RuntimeError if libpng fails.
std::vector<unsigned char> encodePngRgb8(int width, int height, PngCompression compression,
                                         const std::function<void(int y, uint8_t* out)>& row);

/// Bytes on transparent huge pages (core/huge_pages.h): a 720p PNG's megabyte took some 260
/// fresh 4 KiB pages in a std::vector, one fault each, where a huge page takes one.
using HugeBytes = std::vector<unsigned char, HugePageAllocator<unsigned char>>;

/// The same PNG into `out` (its bytes replaced; a kept buffer is reused).
void encodePngRgb8(HugeBytes& out, int width, int height, PngCompression compression,
                   const std::function<void(int y, uint8_t* out)>& row);

}  // namespace j4d::detail
