#pragma once
// Sparse narrow-band level sets through OpenVDB (libjulia4d_vdb.so, loaded on first use like the
// other modules, io/modules.h): julia4d mesh fills one block of 8^3 voxels at a time, so memory
// grows with the surface, not with the grid; the level set is then meshed (OpenVDB's
// volume-to-mesh, closed and manifold) or written as a .vdb file (the level set and/or a fog
// density grid).
//
// Index space: voxel (i, j, k) has its centre at origin + voxelSize (i, j, k). Values are signed
// distances in world units, negative inside; the band is `bandVoxels` voxels either side, and
// every voxel not stored reads +band (outside) unless it lies in a block added with addInside.

#include <array>
#include <cstddef>
#include <string>

#include "io/mesh.h"

namespace j4d {

namespace detail {
struct LevelSetGrid;
}

/// Voxels along each side of the blocks a LevelSet is filled with.
inline constexpr int LEVEL_SET_BLOCK = 8;

/// The index of voxel (x, y, z) (0 .. 7 each) within a block's 512 values: z varies fastest.
constexpr int blockOffset(int x, int y, int z) {
    return (x * LEVEL_SET_BLOCK + y) * LEVEL_SET_BLOCK + z;
}

/// Which grids a .vdb file gets: the level set ("surface", class level set) and/or the fog
/// volume ("density": 1 inside, 0 outside, a ramp across the inner half of the band).
struct VdbGrids {
    bool levelSet = true;
    bool density = true;
};

class LevelSet {
  public:
    /// Loads the module (ModuleError if it is missing).
    LevelSet(double voxelSize, const std::array<double, 3>& origin, double bandVoxels);
    ~LevelSet();
    LevelSet(const LevelSet&) = delete;
    LevelSet& operator=(const LevelSet&) = delete;

    /// The block whose first voxel is (x, y, z) (multiples of 8): 512 values in blockOffset order.
    /// Values are clamped to the band; those within it are the active voxels.
    void addBlock(int x, int y, int z, const float* values);
    /// The block at (x, y, z) lies wholly inside: an inactive tile of -band.
    void addInside(int x, int y, int z);

    /// The zero level set as triangles (quads split along their shorter diagonal), in world
    /// units, wound counter-clockwise seen from outside; no normals or colours.
    TriangleMesh mesh() const;
    /// Writes the grids to `path` (.vdb), whole or not at all (RuntimeError).
    void writeVdb(const std::string& path, const VdbGrids& grids) const;
    /// Bytes the grid holds now.
    size_t memoryBytes() const;
    double voxelSize() const { return m_voxelSize; }

  private:
    detail::LevelSetGrid* m_grid;
    double m_voxelSize;
};

}  // namespace j4d
