#include "io/volume.h"

#include "io/vdb_module.h"

namespace j4d {

namespace {
const detail::VdbModule& vdbModule() {
    static const auto& table = reinterpret_cast<const detail::VdbModule&>(
        loadModule(detail::VDB_MODULE_FILE, detail::VDB_MODULE_ENTRY, "meshing and writing volumes"));
    return table;
}
}  // namespace

LevelSet::LevelSet(double voxelSize, const std::array<double, 3>& origin, double bandVoxels)
    : m_grid(vdbModule().create(voxelSize, origin, bandVoxels)), m_voxelSize(voxelSize) {}

LevelSet::~LevelSet() {
    vdbModule().destroy(m_grid);
}

void LevelSet::addBlock(int x, int y, int z, const float* values) {
    vdbModule().addBlock(m_grid, x, y, z, values);
}

void LevelSet::addInside(int x, int y, int z) {
    vdbModule().addInside(m_grid, x, y, z);
}

TriangleMesh LevelSet::mesh() const {
    return vdbModule().mesh(m_grid);
}

void LevelSet::writeVdb(const std::string& path, const VdbGrids& grids) const {
    vdbModule().writeVdb(m_grid, path, grids);
}

size_t LevelSet::memoryBytes() const {
    return vdbModule().memoryBytes(m_grid);
}

}  // namespace j4d
