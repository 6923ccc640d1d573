#pragma once
// julia4d mesh: the set intersected with the camera's 3D slice (the 3-space eye + span(R, U, F)
// the rays travel in, render/camera.h), as a narrow-band level set (io/volume.h) and as a closed,
// manifold triangle mesh of its zero level.
//
// Mesh coordinates: x along R, y along F, z along U (so Blender's front view, which looks down +y
// with z up, shows the camera's picture), origin at the slice's point nearest the 4D origin.
//
// Sampling, in bounded memory: a coarse pass of ball certificates (fractal/queries.h) finds a box
// that holds every inside point; the box is cut into blocks of 8^3 voxels and swept in slabs of
// one block's thickness, keeping the membership of 10 voxel layers at a time (the slab and one
// layer either side). A block whose membership, with the one-voxel rim around it, is all outside
// is not stored; all inside becomes a tile; mixed becomes a leaf of signed distance estimates
// (fractal/boundary_field.h) whose signs are the membership test's. Chunks certified empty are
// skipped without iterating.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "io/mesh.h"
#include "io/volume.h"
#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

/// The slice's frame: point(x, y, z) = centre + x ex + y ey + z ez.
struct SliceFrame {
    Vec4 centre{0}, ex{0}, ey{0}, ez{0};  // ex = R, ey = F, ez = U
    Vec4 point(double x, double y, double z) const { return centre + x * ex + y * ey + z * ez; }
};
SliceFrame sliceFrame(const Scene& scene);

/// Inside the rendered set at world point p: the membership test, less what scene.cut removes;
/// `distance` (if given) receives the signed distance estimate within the slice.
bool insideSlice(const Scene& scene, const SliceFrame& frame, const Vec4& p, double* distance = nullptr);

struct SliceOptions {
    int resolution = 256;    // voxels along the longest side of the box
    double bandVoxels = 3;   // half-width of the narrow band
    int threads = 0;         // 0 = all cores
    const std::atomic<bool>* cancel = nullptr;  // checked after every slab: throws Interrupted
    std::function<void(int slab, int slabs)> progress;
};

struct SliceStats {
    std::array<int, 3> voxels{};        // grid size
    double voxelSize = 0;               // scene units
    std::array<double, 3> boxLo{}, boxHi{};  // the certified box, mesh coordinates
    uint64_t insideVoxels = 0;          // voxel centres the membership test calls inside
    uint64_t leafBlocks = 0, insideBlocks = 0, skippedChunks = 0;
    size_t gridBytes = 0;               // the level set's memory
};

/// Samples the slice. stats.insideVoxels == 0 when the slice misses the set.
std::unique_ptr<LevelSet> sampleSlice(const Scene& scene, const SliceOptions& opt, SliceStats& stats);

struct MeshOptions {
    bool colors = true;     // vertex colours: shading.coloring's albedo, sRGB
    double sizeMm = 0;      // > 0: scale so the longest side of the mesh's box is this (millimetres)
    double minIsland = 0;   // drop connected parts whose volume is below this fraction of the largest's
    bool project = true;    // move each vertex onto the scene's surface (at most half a voxel)
    int threads = 0;
};

struct MeshStats {
    size_t parts = 0, partsRemoved = 0;
    double volume = 0, area = 0;  // after removal and scaling
};

/// Meshes a sampled slice of `scene`: the level set's triangles, small parts removed, normals
/// from the field's gradient (the faces' where that fails), vertices moved onto the surface,
/// colours, scaling.
TriangleMesh sliceMesh(const LevelSet& levelSet, const Scene& scene, const MeshOptions& opt, MeshStats& stats);

/// Enclosed volume (divergence theorem) and surface area of a triangle mesh.
double meshVolume(const TriangleMesh& m);
double meshArea(const TriangleMesh& m);

}  // namespace j4d
