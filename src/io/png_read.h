#pragma once
// 8-bit PNG decoding with libpng's simplified API, in the executable: the frames that resume and
// encode read back are checked and decoded without OpenImageIO, whose PNG reader lets libpng
// print "libpng error: ..." on stderr before julia4d's own line (libpng's simplified API
// keeps its messages in its result). Private to src/io.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace j4d::detail {

struct PngRgb8 {
    bool decoded = false;  // false: not an 8-bit PNG (a 16-bit one is left to OpenImageIO)
    std::string error;     // why the file is not a whole PNG ("" when it is)
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;  // width x height x 3 (alpha dropped, grey repeated); empty on error
};

/// Whether `head` (n bytes of a file's start) is PNG's 8-byte signature.
bool isPngSignature(const void* head, size_t n);

/// Why the PNG file held in `bytes` cannot be whole, or nullptr: its first chunk whose length
/// runs past the end of the file. libpng allocates a chunk's claimed length before it reads it
/// (a 225-byte file claiming a 1.9 GB tEXt chunk took 1.9 GB).
const char* pngChunkProblem(const std::string& bytes);

/// Decodes the PNG file held in `bytes`. With expectW > 0, a file of another size is an error
/// stated from its header ("it is 32x24, the frames are 64x48"), before any pixel is decoded.
PngRgb8 decodePngRgb8(const std::string& bytes, int expectW = 0, int expectH = 0);

}  // namespace j4d::detail
