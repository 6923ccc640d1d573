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

/// Loads the module that reads and writes the pixels (libjulia4d_oiio.so, io/modules.h) if it is
/// not loaded yet; throws ModuleError. Commands that will write images call it before they
/// render, so a missing module shows at once; every function below that touches pixels loads
/// it on first use anyway.
void requireImageModule();

/// requireImageModule() where writing `path` needs it: PNG (and "-", a PNG on stdout) is written
/// with libpng in the executable (io/png_write.h), every other format through the module.
void requireImageWriter(const std::string& path);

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
/// linear). Throws BadFileContent if it cannot be decoded, or if its size is not expectW x
/// expectH (when those are positive) - checked on the header, before any pixel is read; a
/// RuntimeError if it cannot be read at all.
std::vector<uint8_t> loadRgb8(const std::string& path, int& width, int& height, int expectW = 0, int expectH = 0);

/// The largest image readImage() reads (pixels), so no header makes it allocate without bound.
inline constexpr long long MAX_READ_PIXELS = 100'000'000;

/// Why a frame is refused for its size, in every reader's words alike (a BadFileContent's reason).
inline std::string frameSizeProblem(int width, int height, int expectW, int expectH) {
    return "it is " + std::to_string(width) + "x" + std::to_string(height) + ", the frames are " +
           std::to_string(expectW) + "x" + std::to_string(expectH);
}

}  // namespace j4d
