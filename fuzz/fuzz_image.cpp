// libFuzzer target: arbitrary bytes as a frame on disk, read the two ways `animate --resume` and
// `encode` read frames (libjulia4d_oiio.so): checkImage (is it a whole image of this size?) and
// loadRgb8 (its 8-bit pixels, the size checked on the header first). The first byte picks the
// extension (.png .tif .jpg .exr) and the expected size. Only RuntimeError is expected.

#include <cstdio>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "fuzz_common.h"
#include "io/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace j4d;
    if (size < 1) return -1;
    static const char* const EXT[] = {".png", ".tif", ".jpg", ".exr"};
    const std::string path = "/tmp/julia4d-fuzz-image-" + std::to_string(::getpid()) + EXT[data[0] & 3];
    const int side = 1 + ((data[0] >> 2) & 15);  // the size resume expects: 1x1 .. 16x16
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        if (!f) return 0;
        std::fwrite(data + 1, 1, size - 1, f);
        std::fclose(f);
    }
    (void)checkImage(path, side, side);
    try {
        int w = 0, h = 0;
        // Always with the expected size, as resume and encode read (the size is checked on the
        // header first): a claimed size up to the 100-megapixel cap would cost a 300 MB buffer.
        std::vector<uint8_t> rgb = loadRgb8(path, w, h, side, side);
        if (w != side || h != side || rgb.size() != size_t(side) * side * 3) std::abort();
    } catch (const RuntimeError&) {
    }
    std::remove(path.c_str());
    return 0;
}
