#include "io/modules.h"

#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <fmt/format.h>
#include <string_view>

#include "core/input_file.h"
#include "core/log.h"

namespace j4d {

namespace {
std::string g_homeDir, g_homeName;  // set once, before any module loads
}

void setModuleHome(const std::string& dir, const std::string& name) {
    g_homeDir = dir;
    g_homeName = name;
}

// What the modules call back into that no executable need call itself: referenced here (kept by
// `used`) so that the linker takes it from the static library into every executable that
// loads a module, and ENABLE_EXPORTS exports it.
[[gnu::used]] static const void* const MODULE_CALLBACKS[] = {
    reinterpret_cast<const void*>(&logLibrary),
    reinterpret_cast<const void*>(&verbose),
    reinterpret_cast<const void*>(&checkInputFile),
};

std::string moduleDir() {
    if (const char* dir = std::getenv("JULIA4D_MODULE_DIR"); dir && *dir) return dir;
    if (!g_homeDir.empty()) return g_homeDir;
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string(".") : exe.parent_path().string();
}

const ModuleHeader& loadModule(const char* file, const char* entry, const char* purpose) {
    const std::string path = (std::filesystem::path(moduleDir()) / file).string();
    const std::string hint = std::getenv("JULIA4D_MODULE_DIR") ? " (from $JULIA4D_MODULE_DIR)"
                             : " (it belongs " + (g_homeName.empty() ? "beside the julia4d executable" : "in " + g_homeName) +
                                   ", or set JULIA4D_MODULE_DIR to its folder)";
    auto fail = [&](std::string_view why) {
        std::string w(why);
        if (auto n = w.find('\n'); n != std::string::npos) w.resize(n);
        return ModuleError(fmt::format("{} needs the module {}, which did not load{}: {}", purpose, path, hint,
                                       escapeText(w)));
    };
    // RTLD_NOW: a symbol missing from this executable shows here, not halfway through a frame.
    // RTLD_LOCAL: OpenImageIO's and FFmpeg's own symbols stay out of the global scope.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* e = ::dlerror();
        throw fail(e ? e : "unknown error");
    }
    using Entry = const ModuleHeader* (*)();
    auto get = reinterpret_cast<Entry>(::dlsym(handle, entry));
    // A refused file is left open, as a loaded module is: closing it would run its libraries'
    // destructors early and orphan what their constructors allocated (LeakSanitizer reports it).
    if (!get) {
        throw fail(fmt::format("it has no {}() (not a julia4d module)", entry));
    }
    const ModuleHeader* table = get();
    if (!table || table->abi != MODULE_ABI || std::string_view(table->version) != JULIA4D_VERSION) {
        std::string built = table ? fmt::format("julia4d {} (module interface {})", table->version, table->abi) : "?";
        throw fail(fmt::format("it comes from {}, this is julia4d {} (module interface {})", built, JULIA4D_VERSION,
                               MODULE_ABI));
    }
    return *table;  // never closed: the module's code and objects live until exit
}

}  // namespace j4d
