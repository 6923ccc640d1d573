#pragma once
// The table libjulia4d_studio.so exports (io/modules.h): runStudio() of studio/server.h, whose
// HTTP server (cpp-httplib) is the only part of julia4d that needs OpenSSL, zlib and brotli.

#include <atomic>

#include "io/modules.h"
#include "studio/server.h"

namespace j4d::studio {

/// The module's runStudio (studio/http_server.cpp).
int serveStudio(const StudioOptions& options, const std::atomic<bool>& stop);

namespace detail {

struct StudioModule {
    ModuleHeader header;
    int (*runStudio)(const StudioOptions& options, const std::atomic<bool>& stop);
};

inline constexpr const char* STUDIO_MODULE_FILE = "libjulia4d_studio.so";
inline constexpr const char* STUDIO_MODULE_ENTRY = "julia4d_studio_module";

}  // namespace detail

}  // namespace j4d::studio
