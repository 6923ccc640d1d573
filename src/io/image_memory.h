#pragma once
// Still images encoded in memory: the studio's live view, and what writeImage puts in a .png.

#include <vector>

#include "core/image.h"

namespace j4d {

/// The image as an 8-bit sRGB RGB PNG, the same pixels writeImage() puts in a .png file.
/// `compression` is zlib's level (0-9): the studio favours speed over size on loopback.
std::vector<unsigned char> encodePng(const Image& img, int compression = 1);

}  // namespace j4d
