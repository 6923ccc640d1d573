// julia4d mesh: the set's 3D slice as a mesh (.ply .obj .stl) or a volume (.vdb).

#include "cli/commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "core/error.h"
#include "core/progress.h"
#include "io/mesh.h"
#include "io/volume.h"
#include "pipeline/slice_mesh.h"
#include "scene/params.h"
#include "timeline/scene_doc.h"

namespace j4d::cli {

namespace {

std::string lowerExt(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

VdbGrids parseGrids(const std::string& s) {
    if (s == "both") return {true, true};
    if (s == "sdf") return {true, false};
    if (s == "density") return {false, true};
    throw InputError(CMDLINE, "--grids", "expected sdf, density or both, got \"" + s + "\"");
}

}  // namespace

int meshCommand(const MeshArgs& a) {
    // Flags first (nothing is read or created before they pass).
    const std::string ext = lowerExt(a.output);
    const bool volume = ext == ".vdb";
    if (!volume && !isMeshPath(a.output))
        throw InputError(CMDLINE, "--output",
                         "unknown mesh extension in \"" + a.output + "\" (use .ply, .obj, .stl or .vdb)");
    const VdbGrids grids = parseGrids(a.grids);
    if (!volume && a.grids != "both") throw InputError(CMDLINE, "--grids", "only a .vdb output has grids");
    if (volume && (a.sizeMm > 0 || a.minIsland > 0 || a.noColors))
        throw InputError(CMDLINE, a.sizeMm > 0 ? "--size-mm" : a.minIsland > 0 ? "--min-island" : "--no-colors",
                         "applies to meshes (.ply .obj .stl), not to a .vdb volume");
    checkOutputPath(a.output, "--output");
    std::error_code ec;
    if (std::filesystem::equivalent(a.output, a.scene, ec))
        throw InputError(CMDLINE, "--output", "is the scene file itself");

    SceneDoc doc = loadSceneFile(a.scene);
    for (size_t i = 0; i < a.sets.size(); ++i) applyOverride(doc, a.sets[i], int(i + 1));
    doc.validate();

    const auto start = std::chrono::steady_clock::now();
    auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    const bool tty = ::isatty(2);
    int lastPercent = -1;
    SliceOptions so;
    so.resolution = a.resolution;
    so.threads = a.threads;
    so.cancel = &g_interrupted;
    if (!a.quiet)
        so.progress = [&](int slab, int slabs) {
            const int percent = int(100.0 * slab / slabs);
            if (tty) {
                std::fprintf(stderr, "\rmesh: sampling %3d%% (%s)", percent, formatDuration(seconds()).c_str());
                if (slab == slabs) std::fputc('\n', stderr);
            } else if (percent / 10 != lastPercent / 10 || slab == slabs) {
                std::fprintf(stderr, "mesh: sampling %d%% (%s)\n", percent, formatDuration(seconds()).c_str());
            }
            lastPercent = percent;
        };
    SliceStats ss;
    std::unique_ptr<LevelSet> level = sampleSlice(doc.scene, so, ss);
    if (!level || ss.insideVoxels == 0)
        throw InputError({doc.file.empty() ? a.scene : doc.file, 0, 0}, "camera",
                         fmt::format("the camera's 3D slice holds no point of the set at --resolution {} (move "
                                     "camera.position or camera.limbo, or raise --resolution)",
                                     a.resolution));
    if (g_interrupted) throw Interrupted();
    const auto& v = ss.voxels;
    std::string summary = fmt::format("mesh: {}x{}x{} voxels of {:.5g}, {} inside, {} leaf blocks, grid {:.1f} MiB",
                                      v[0], v[1], v[2], ss.voxelSize, ss.insideVoxels, ss.leafBlocks,
                                      double(ss.gridBytes) / (1 << 20));
    if (volume) {
        level->writeVdb(a.output, grids);
        if (!a.quiet) std::fprintf(stderr, "%s; wrote %s (%s)\n", summary.c_str(), a.output.c_str(),
                                   formatDuration(seconds()).c_str());
        return 0;
    }
    MeshOptions mo;
    mo.colors = !a.noColors;
    mo.sizeMm = a.sizeMm;
    mo.minIsland = a.minIsland;
    mo.threads = a.threads;
    MeshStats ms;
    TriangleMesh mesh = sliceMesh(*level, doc.scene, mo, ms);
    level.reset();
    if (g_interrupted) throw Interrupted();
    writeMesh(mesh, a.output);
    if (!a.quiet)
        std::fprintf(stderr, "%s\nmesh: %zu vertices, %zu triangles, %zu parts (%zu removed), volume %.6g, area %.6g%s; wrote %s (%s)\n",
                     summary.c_str(), mesh.vertexCount(), mesh.triangleCount(), ms.parts, ms.partsRemoved, ms.volume,
                     ms.area, a.sizeMm > 0 ? " (mm)" : "", a.output.c_str(), formatDuration(seconds()).c_str());
    return 0;
}

}  // namespace j4d::cli
