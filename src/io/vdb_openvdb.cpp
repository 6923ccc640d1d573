// libjulia4d_vdb.so: sparse level sets through OpenVDB, loaded on first use (io/modules.h). The
// contracts are in io/volume.h; the executable's io/volume.cpp forwards to the table at the end
// of this file and provides the temporaries used here.

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "core/error.h"
#include "io/temp_file.h"
#include "io/vdb_module.h"

namespace j4d::detail {

struct LevelSetGrid {
    openvdb::FloatGrid::Ptr grid;
    float band = 0;  // world units
};

namespace {

using openvdb::Coord;
using openvdb::FloatGrid;
using Leaf = openvdb::FloatTree::LeafNodeType;
static_assert(Leaf::DIM == LEVEL_SET_BLOCK, "io/volume.h's blocks are OpenVDB's leaf nodes");

LevelSetGrid* create(double voxelSize, const std::array<double, 3>& origin, double bandVoxels) {
    static const bool ready = [] {
        openvdb::initialize();
        return true;
    }();
    (void)ready;
    auto* g = new LevelSetGrid;
    g->band = float(bandVoxels * voxelSize);
    g->grid = FloatGrid::create(g->band);
    auto xform = openvdb::math::Transform::createLinearTransform(voxelSize);
    xform->postTranslate(openvdb::Vec3d(origin[0], origin[1], origin[2]));
    g->grid->setTransform(xform);
    g->grid->setGridClass(openvdb::GRID_LEVEL_SET);
    g->grid->setName("surface");
    return g;
}

void destroy(LevelSetGrid* g) {
    delete g;
}

void addBlock(LevelSetGrid* g, int x, int y, int z, const float* values) {
    auto* leaf = new Leaf(Coord(x, y, z), g->band, false);
    // blockOffset(x, y, z) is OpenVDB's own leaf order (z fastest).
    for (openvdb::Index i = 0; i < Leaf::SIZE; ++i) {
        const float v = values[i];
        if (std::abs(v) < g->band)
            leaf->setValueOn(i, v);
        else
            leaf->setValueOff(i, v < 0 ? -g->band : g->band);
    }
    g->grid->tree().addLeaf(leaf);
}

void addInside(LevelSetGrid* g, int x, int y, int z) {
    g->grid->tree().addTile(1, Coord(x, y, z), -g->band, false);
}

TriangleMesh mesh(const LevelSetGrid* g) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    // Adaptivity 0: one vertex per voxel the surface crosses, a quad per crossed voxel edge; cells
    // the surface passes through more than once get a vertex per sheet, so the mesh is manifold.
    openvdb::tools::volumeToMesh(*g->grid, points, tris, quads, 0.0, 0.0);
    TriangleMesh m;
    m.positions.resize(points.size() * 3);
    for (size_t i = 0; i < points.size(); ++i)
        for (int c = 0; c < 3; ++c) m.positions[i * 3 + size_t(c)] = points[i][c];
    std::vector<openvdb::Vec3s>().swap(points);
    m.triangles.reserve((tris.size() + 2 * quads.size()) * 3);
    // OpenVDB winds its faces clockwise seen from outside (Houdini's convention): reversed here.
    for (const auto& t : tris) m.triangles.insert(m.triangles.end(), {t[2], t[1], t[0]});
    std::vector<openvdb::Vec3I>().swap(tris);
    auto dist2 = [&](uint32_t a, uint32_t b) {
        double s = 0;
        for (int c = 0; c < 3; ++c) {
            const double d = double(m.positions[a * 3 + uint32_t(c)]) - m.positions[b * 3 + uint32_t(c)];
            s += d * d;
        }
        return s;
    };
    for (const auto& q : quads) {
        if (dist2(q[0], q[2]) <= dist2(q[1], q[3]))
            m.triangles.insert(m.triangles.end(), {q[2], q[1], q[0], q[3], q[2], q[0]});
        else
            m.triangles.insert(m.triangles.end(), {q[3], q[1], q[0], q[3], q[2], q[1]});
    }
    return m;
}

void writeVdb(const LevelSetGrid* g, const std::string& path, const VdbGrids& which) {
    openvdb::GridPtrVec grids;
    if (which.levelSet) grids.push_back(g->grid);
    if (which.density) {
        FloatGrid::Ptr fog = g->grid->deepCopy();
        openvdb::tools::sdfToFogVolume(*fog);
        fog->setName("density");
        grids.push_back(fog);
    }
    const std::string tmp = tempSibling(path);
    ScopedTemporary guard(tmp);
    try {
        openvdb::io::File file(tmp);
        file.write(grids);
        file.close();
    } catch (const std::exception& e) {
        std::remove(tmp.c_str());
        throw RuntimeError(fmt::format("{}: cannot write the volume: {}", path, e.what()));
    }
    commitTemporary(tmp, path);
}

size_t memoryBytes(const LevelSetGrid* g) {
    return size_t(g->grid->memUsage());
}

const VdbModule TABLE = {
    {MODULE_ABI, JULIA4D_VERSION}, create, destroy, addBlock, addInside, mesh, writeVdb, memoryBytes,
};

}  // namespace

}  // namespace j4d::detail

extern "C" __attribute__((visibility("default"))) const j4d::ModuleHeader* julia4d_vdb_module() {
    return &j4d::detail::TABLE.header;
}
