#pragma once
// Still images through OpenImageIO. The format follows the extension:
//   .png  8-bit sRGB RGB          .tif/.tiff  16-bit sRGB RGB        .jpg  8-bit sRGB
//   .exr  float linear R, G, B, A, Z (Z = depth t; A = 0 and Z = +inf where the ray missed),
//         then the image's extra channels (Image::auxNames: N.x ... P.w, diffuse.R ...)
// Files are written under a temporary name in the same folder and renamed when complete, so a
// failed or interrupted write never leaves a partial file under the final name.

#include <string>
#include <vector>

#include "core/image.h"

namespace j4d {

/// True if writeImage() knows the extension of `path`.
bool isImagePath(const std::string& path);

void writeImage(const Image& img, const std::string& path);

/// Pixels of any image OpenImageIO reads, as float, `channels` per pixel (names in `names`).
struct LoadedImage {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> names;
    std::vector<float> pixels;
};
LoadedImage readImage(const std::string& path);

/// Writes raw bytes under a temporary name and renames it to path (for JSON, YAML, ...).
void writeFileAtomic(const std::string& path, const std::string& contents);

/// A temporary sibling of path that keeps its extension: "dir/.name.tmp-PID.ext".
std::string tempSibling(const std::string& path);

}  // namespace j4d
