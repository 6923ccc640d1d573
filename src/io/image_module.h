#pragma once
// The table libjulia4d_oiio.so exports (io/modules.h): the OpenImageIO half of io/image_io.h
// (every format but PNG, which io/png_write.h writes, and all reading). The functions there
// forward to it; see that header for the contracts.
// Private to src/io.

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/image_io.h"
#include "io/modules.h"

namespace j4d::detail {

struct ImageModule {
    ModuleHeader header;
    void (*writeImage)(const Image& img, const std::string& path);
    LoadedImage (*readImage)(const std::string& path);
    std::string (*checkImage)(const std::string& path, int width, int height);
    std::vector<uint8_t> (*loadRgb8)(const std::string& path, int& width, int& height, int expectW, int expectH);
};

inline constexpr const char* IMAGE_MODULE_FILE = "libjulia4d_oiio.so";
inline constexpr const char* IMAGE_MODULE_ENTRY = "julia4d_image_module";

/// The loaded table (the first call loads the module; throws ModuleError).
const ImageModule& imageModule();

}  // namespace j4d::detail
