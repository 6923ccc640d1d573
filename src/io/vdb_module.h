#pragma once
// The table libjulia4d_vdb.so exports (io/modules.h): the OpenVDB half of io/volume.h, whose
// LevelSet forwards to it (see that header for the contracts).
// Private to src/io.

#include <array>
#include <cstddef>
#include <string>

#include "io/modules.h"
#include "io/volume.h"

namespace j4d::detail {

struct VdbModule {
    ModuleHeader header;
    LevelSetGrid* (*create)(double voxelSize, const std::array<double, 3>& origin, double bandVoxels);
    void (*destroy)(LevelSetGrid*);
    void (*addBlock)(LevelSetGrid*, int x, int y, int z, const float* values);
    void (*addInside)(LevelSetGrid*, int x, int y, int z);
    TriangleMesh (*mesh)(const LevelSetGrid*);
    void (*writeVdb)(const LevelSetGrid*, const std::string& path, const VdbGrids& grids);
    size_t (*memoryBytes)(const LevelSetGrid*);
};

inline constexpr const char* VDB_MODULE_FILE = "libjulia4d_vdb.so";
inline constexpr const char* VDB_MODULE_ENTRY = "julia4d_vdb_module";

}  // namespace j4d::detail
