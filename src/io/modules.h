#pragma once
// The parts of julia4d that need OpenImageIO, FFmpeg or cpp-httplib live in shared modules beside
// the executable and are loaded on first use (dlopen), so that the commands which read and write
// no images (--version, keys, validate, sample, render --pixel) never map those libraries: through
// Debian's packages they reach about 260 shared objects, whose relocation and static constructors
// cost 0.35 s of CPU (0.5-0.8 s of wall time) at every process start.
//   libjulia4d_oiio.so    still images: io/image_io.h (writeImage, readImage, ...), io/image_memory.h
//   libjulia4d_av.so      video and sound: io/video.h, io/audio_decode.h
//   libjulia4d_studio.so  the studio's HTTP server: studio/server.h (runStudio)
//   libjulia4d_vdb.so     OpenVDB level sets, meshing and .vdb files: io/volume.h (julia4d mesh)
// A module is looked for in $JULIA4D_MODULE_DIR when that is set, else in the folder of the
// running executable (/proc/self/exe). It exports one C function returning a table of function
// pointers (io/image_module.h, io/av_module.h) and calls back into the executable for the
// shared parts (temporaries, atomic writes, errors), which the executable exports for it.

#include <string>

#include "core/error.h"

namespace j4d {

/// A module that cannot be loaded (missing, unreadable, or from another build): an installation
/// problem, reported by main() as one line with exit status 2.
class ModuleError : public RuntimeError {
  public:
    using RuntimeError::RuntimeError;
};

/// Bumped whenever a module table, or an error a module throws (core/error.h), changes; a module
/// built with another value is refused.
inline constexpr int MODULE_ABI = 3;

/// Every module table starts with this header.
struct ModuleHeader {
    int abi;           // MODULE_ABI of the module's build
    const char* version;  // JULIA4D_VERSION of the module's build
};

/// The folder modules are loaded from: $JULIA4D_MODULE_DIR, else the one setModuleHome()
/// gave, else the executable's folder.
std::string moduleDir();
/// For a host that is not a julia4d executable (the Python module): where its modules are, and
/// the word for it in messages ("the julia4d Python package").
void setModuleHome(const std::string& dir, const std::string& name);

/// Opens `file` (e.g. "libjulia4d_oiio.so") in moduleDir() and returns the table its C function
/// `entry` gives, after checking its header. `purpose` says what needs it ("writing images").
/// Throws ModuleError. Loaded modules stay loaded; each call opens the file again only if the
/// earlier one failed (callers cache the table).
const ModuleHeader& loadModule(const char* file, const char* entry, const char* purpose);

}  // namespace j4d
