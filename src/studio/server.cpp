#include "studio/server.h"

#include "studio/server_module.h"

namespace j4d::studio {

// The HTTP server is in libjulia4d_studio.so (studio/http_server.cpp); it calls back into the
// session, edits and assets here, which the executable links whole for it (CMakeLists.txt).
int runStudio(const StudioOptions& options, const std::atomic<bool>& stop) {
    static const auto& table = reinterpret_cast<const detail::StudioModule&>(
        loadModule(detail::STUDIO_MODULE_FILE, detail::STUDIO_MODULE_ENTRY, "julia4d studio (its HTTP server)"));
    return table.runStudio(options, stop);
}

}  // namespace j4d::studio
