#pragma once
// Still images through OpenImageIO. The format follows the extension:
//   .png  8-bit sRGB RGB          .tif/.tiff  16-bit sRGB RGB        .jpg  8-bit sRGB
//   .exr  float linear R, G, B, A, Z (Z = depth t; A = 0 and Z = +inf where the ray missed),
//         then the image's extra channels (Image::auxNames: N.x ... P.w, diffuse.R ...)
// Files are written under a temporary name in the same folder and renamed when complete, so a
// failed or interrupted write never leaves a partial file under the final name.

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"

namespace j4d {

/// Sets OpenImageIO's process-wide options for julia4d, once (thread-safe; every reader and
/// writer here calls it first). "threads" = 1: each call converts, compresses and decompresses
/// on the calling thread. julia4d already runs its own threads (a frame is written while the
/// next renders on all cores), the case OpenImageIO's documentation gives for 1; and
/// OpenImageIO's pool synchronises inside Debian's uninstrumented libOpenImageIO_Util, so its
/// hand-offs read as data races under ThreadSanitizer (seen: the TIFF reader asking whether it
/// runs in the pool, against a worker registering itself). Per-object threads(1) is not enough:
/// the TIFF plugin consults the pool whatever ImageInput::threads() says.
void setupImageLibrary();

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

/// Where a write to `path` goes. "-" and /dev/stdout are stdout (fd 1, at its position); an existing device, fifo or
/// socket (also through a link, as /dev/stdout) is written in place, never replaced; a link to a plain file is replaced
/// atomically through the link; anything else gets a temporary and a rename.
struct OutputTarget {
    std::string path;      // the file to replace (a link's target), or what to open in place
    bool inPlace = false;  // write into the existing node, no temporary
    bool isStdout = false;
    int fd = -1;  // /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: that descriptor
};
OutputTarget outputTarget(const std::string& path);

/// Writes bytes to `path` as outputTarget() says: whole or not at all (every write and the
/// close are checked; on failure the temporary is removed and RuntimeError thrown).
void writeFileAtomic(const std::string& path, const void* data, size_t size);
void writeFileAtomic(const std::string& path, const std::string& contents);

/// fsyncs a written file; on failure removes it and throws RuntimeError naming `what`.
void syncFile(const std::string& file, const std::string& what);

/// "" if `path` is a whole image of width x height (the header agrees and every pixel decodes:
/// PNG checks its CRCs, a truncated file fails), otherwise why not.
std::string checkImage(const std::string& path, int width, int height);

/// 8-bit sRGB RGB pixels of an image file (PNG/TIFF/JPEG as stored, EXR converted from
/// linear). Throws RuntimeError if it cannot be read, or if its size is not expectW x expectH
/// (when those are positive) - checked on the header, before any pixel is read.
std::vector<uint8_t> loadRgb8(const std::string& path, int& width, int& height, int expectW = 0, int expectH = 0);

/// The largest image readImage() reads (pixels), so no header makes it allocate without bound.
inline constexpr long long MAX_READ_PIXELS = 100'000'000;

}  // namespace j4d
