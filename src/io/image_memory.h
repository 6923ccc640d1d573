#pragma once
// Still images encoded in memory: the studio's live view, and what writeImage puts in a .png.

#include <vector>

#include "core/image.h"

namespace j4d {

/// What writeImage() compresses a .png file with: deflate's run-length strategy over rows
/// filtered by Up. On rendered frames, whose dither defeats deflate's search for matches, it
/// takes a third of the time of zlib level 3 with libpng's adaptive filters and gives 7-10%
/// smaller files (docs/performance.md, "PNG writing").
inline constexpr int PNG_FILE_COMPRESSION = -1;

/// The image as an 8-bit sRGB RGB PNG, the same pixels writeImage() puts in a .png file.
/// `compression` is zlib's level (0-9: the studio stores its live view's rows on loopback) or
/// PNG_FILE_COMPRESSION.
std::vector<unsigned char> encodePng(const Image& img, int compression = PNG_FILE_COMPRESSION);

}  // namespace j4d
