#pragma once
// The studio page's files (src/studio/web/), embedded into the binary at build time by
// cmake/embed_assets.cmake, so the server needs nothing from the disk and no network.

#include <cstddef>
#include <string_view>

namespace j4d::studio {

struct Asset {
    const char* name;  // file name, e.g. "studio.js"
    const char* mime;  // Content-Type
    const unsigned char* data;
    size_t size;
};

/// The embedded file of that name, or nullptr.
const Asset* findAsset(std::string_view name);

}  // namespace j4d::studio
