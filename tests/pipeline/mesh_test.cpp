// julia4d mesh: the slice's level set and mesh (pipeline/slice_mesh.h), the mesh formats
// (io/mesh.h) and the command's flags. Blender reads the same files in tests/pipeline/blender_export.py.

#include <catch2/catch.hpp>
#include <atomic>
#include <cmath>
#include <cstring>
#include <sstream>
#include <fstream>
#include <map>
#include <numbers>

#include "core/error.h"
#include "io/mesh.h"
#include "io/volume.h"
#include "pipeline/slice_mesh.h"
#include "timeline/scene_doc.h"
#include "util.h"

using namespace j4d;
using test::sceneFrom;
using test::runJulia;

namespace {

struct Sampled {
    std::unique_ptr<LevelSet> level;
    SliceStats stats;
    TriangleMesh mesh;
    MeshStats meshStats;
};

Sampled sampleAndMesh(const Scene& s, int resolution, MeshOptions mo = {}) {
    Sampled r;
    SliceOptions so;
    so.resolution = resolution;
    r.level = sampleSlice(s, so, r.stats);
    REQUIRE(r.level);
    r.mesh = sliceMesh(*r.level, s, mo, r.meshStats);
    return r;
}

/// Every undirected edge in exactly two triangles, once in each direction (closed, manifold at
/// its edges, consistently wound); returns the number of edges that break it.
size_t badEdges(const TriangleMesh& m) {
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t t = 0; t < m.triangleCount(); ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = m.triangles[t * 3 + size_t(k)], b = m.triangles[t * 3 + size_t((k + 1) % 3)];
            ++directed[{a, b}];
        }
    size_t bad = 0;
    for (const auto& [e, count] : directed) {
        auto back = directed.find({e.second, e.first});
        if (count != 1 || back == directed.end() || back->second != 1) ++bad;
    }
    return bad;
}

/// An analytic signed distance to two balls, filled in blocks as sampleSlice fills them.
void fillBalls(LevelSet& level, double h, const std::vector<std::array<double, 4>>& balls, int blocks) {
    std::vector<float> v(512);
    for (int bz = 0; bz < blocks; ++bz)
        for (int by = 0; by < blocks; ++by)
            for (int bx = 0; bx < blocks; ++bx) {
                bool near = false;
                for (int x = 0; x < 8; ++x)
                    for (int y = 0; y < 8; ++y)
                        for (int z = 0; z < 8; ++z) {
                            const double p[3] = {(bx * 8 + x) * h, (by * 8 + y) * h, (bz * 8 + z) * h};
                            double d = 1e9;
                            for (const auto& b : balls)
                                d = std::min(d, std::sqrt((p[0] - b[0]) * (p[0] - b[0]) + (p[1] - b[1]) * (p[1] - b[1]) +
                                                          (p[2] - b[2]) * (p[2] - b[2])) -
                                                    b[3]);
                            v[size_t(blockOffset(x, y, z))] = float(d);
                            near |= std::abs(d) < 4 * h;
                        }
                if (near) level.addBlock(bx * 8, by * 8, bz * 8, v.data());
            }
}

}  // namespace

TEST_CASE("mesh: the default scene's slice is closed and its volume is the inside voxels'", "[mesh]") {
    const Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\n");
    Sampled r = sampleAndMesh(s, 96);
    INFO(r.mesh.triangleCount() << " triangles");
    REQUIRE(r.mesh.triangleCount() > 1000);
    CHECK(badEdges(r.mesh) == 0);
    CHECK(r.mesh.normals.size() == r.mesh.positions.size());
    CHECK(r.mesh.colors.size() == r.mesh.positions.size());
    const double voxelVolume = double(r.stats.insideVoxels) * std::pow(r.stats.voxelSize, 3);
    INFO("mesh volume " << r.meshStats.volume << ", voxels " << voxelVolume);
    CHECK(r.meshStats.volume > 0);  // wound counter-clockwise seen from outside
    CHECK(std::abs(r.meshStats.volume / voxelVolume - 1) < 0.03);
    // Every vertex lies on the boundary: inside and outside within a voxel of it.
    const SliceFrame fr = sliceFrame(s);
    const double h = r.stats.voxelSize;
    int off = 0;
    for (size_t v = 0; v < r.mesh.vertexCount(); v += 97) {
        const float* p = &r.mesh.positions[v * 3];
        const float* n = &r.mesh.normals[v * 3];
        const bool inner = insideSlice(s, fr, fr.point(p[0] - h * n[0], p[1] - h * n[1], p[2] - h * n[2]));
        const bool outer = insideSlice(s, fr, fr.point(p[0] + h * n[0], p[1] + h * n[1], p[2] + h * n[2]));
        off += !(inner && !outer);
    }
    CHECK(off * 97 < int(r.mesh.vertexCount()) / 20);  // the normals point out at 95% of the vertices
}

TEST_CASE("mesh: mu = 0 gives a ball of the analytic radius and area in every slice", "[mesh]") {
    // S_n for mu = 0 is the 4-ball |p| <= bailout^(2^-n); the slice w = c cuts it in a ball of
    // radius sqrt(r^2 - c^2) about the slice's centre.
    const double r4 = std::pow(4.0, std::pow(2.0, -8));
    for (double w : {0.0, 0.6}) {
        const Scene s = sceneFrom("fractal: {mu: [0, 0, 0, 0]}\ncamera: {position: [0, 0, 3, " + std::to_string(w) +
                                  "], target: [0, 0, 0, " + std::to_string(w) + "]}\n");
        const double r = std::sqrt(r4 * r4 - w * w);
        Sampled m = sampleAndMesh(s, 80);
        INFO("w " << w << " radius " << r << " voxel " << m.stats.voxelSize);
        CHECK(badEdges(m.mesh) == 0);
        CHECK(m.meshStats.parts == 1);
        double lo = 1e9, hi = 0;
        for (size_t v = 0; v < m.mesh.vertexCount(); ++v) {
            const float* p = &m.mesh.positions[v * 3];
            const double d = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
            lo = std::min(lo, d), hi = std::max(hi, d);
        }
        CHECK(lo > r - 0.02 * m.stats.voxelSize);
        CHECK(hi < r + 0.02 * m.stats.voxelSize);
        CHECK(std::abs(m.meshStats.volume / (4.0 / 3 * std::numbers::pi * r * r * r) - 1) < 0.002);
        CHECK(std::abs(m.meshStats.area / (4 * std::numbers::pi * r * r) - 1) < 0.002);
    }
}

TEST_CASE("mesh: parts below --min-island go, --size-mm scales, every part stays closed", "[mesh]") {
    const double h = 0.1;
    LevelSet level(h, {0, 0, 0}, 3);
    fillBalls(level, h, {{2, 2, 2, 1.2}, {4.2, 4.2, 4.2, 0.4}}, 6);
    const Scene s;  // not the balls' field: no normals or vertices from it
    MeshStats all, kept;
    MeshOptions plain;
    plain.project = false;
    TriangleMesh both = sliceMesh(level, s, plain, all);
    CHECK(all.parts == 2);
    CHECK(badEdges(both) == 0);
    MeshOptions mo = plain;
    mo.minIsland = 0.1;  // the small ball holds (0.4 / 1.2)^3 = 3.7% of the large one's volume
    mo.sizeMm = 50;
    mo.colors = false;
    TriangleMesh big = sliceMesh(level, s, mo, kept);
    CHECK(kept.partsRemoved == 1);
    CHECK(badEdges(big) == 0);
    CHECK(big.colors.empty());
    CHECK(big.vertexCount() < both.vertexCount());
    // The large ball alone, 50 mm across: a ball of radius 25 mm.
    CHECK(std::abs(kept.volume / (4.0 / 3 * std::numbers::pi * 25 * 25 * 25) - 1) < 0.01);
}

TEST_CASE("mesh: sampling stops at the cancel flag", "[mesh]") {
    const Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\n");
    std::atomic<bool> cancel{false};
    SliceOptions so;
    so.resolution = 64;
    so.cancel = &cancel;
    int slabs = 0;
    so.progress = [&](int slab, int) {
        slabs = slab;
        if (slab == 2) cancel = true;
    };
    SliceStats st;
    CHECK_THROWS_AS(sampleSlice(s, so, st), Interrupted);
    CHECK(slabs == 2);
}

TEST_CASE("mesh files: PLY, OBJ and STL hold what the mesh holds", "[mesh][cli]") {
    test::TempDir dir("mesh");
    const std::string scene = dir / "s.yaml";
    test::writeText(scene, "fractal: {mu: [-0.2, 0.8, 0, 0]}\n");
    for (const char* ext : {"ply", "obj", "stl"}) {
        const std::string out = dir / (std::string("m.") + ext);
        auto r = runJulia("mesh " + scene + " -o " + out + " --resolution 48 -q");
        INFO(r.output);
        REQUIRE(r.status == 0);
        const std::string bytes = test::readText(out);
        if (std::string(ext) == "ply") {
            CHECK(bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0) == 0);
            CHECK(bytes.find("property uchar red") != std::string::npos);
            const auto nv = std::stoul(bytes.substr(bytes.find("element vertex ") + 15));
            const auto nf = std::stoul(bytes.substr(bytes.find("element face ") + 13));
            const size_t body = bytes.size() - (bytes.find("end_header\n") + 11);
            CHECK(body == nv * 27 + nf * 13);
        } else if (std::string(ext) == "obj") {
            size_t v = 0, vn = 0, f = 0;
            std::istringstream in(bytes);
            for (std::string line; std::getline(in, line);) {
                v += line.rfind("v ", 0) == 0, vn += line.rfind("vn ", 0) == 0, f += line.rfind("f ", 0) == 0;
            }
            CHECK(v > 100);
            CHECK(v == vn);
            CHECK(f > v);
        } else {
            uint32_t n = 0;
            std::memcpy(&n, bytes.data() + 80, 4);
            CHECK(bytes.size() == 84 + size_t(n) * 50);
            CHECK(n > 100);
        }
    }
    // A volume: OpenVDB's file magic.
    const std::string vdb = dir / "v.vdb";
    auto r = runJulia("mesh " + scene + " -o " + vdb + " --resolution 48 -q");
    REQUIRE(r.status == 0);
    const std::string head = test::readText(vdb).substr(0, 4);
    CHECK(head == std::string("\x20\x42\x44\x56", 4));
}

TEST_CASE("mesh flags: one line, exit 2, nothing written", "[mesh][cli][errors]") {
    test::TempDir dir("meshflags");
    const std::string scene = dir / "s.yaml";
    test::writeText(scene, "fractal: {mu: [-0.2, 0.8, 0, 0]}\n");
    const std::string out = dir / "m.ply";
    struct Case {
        std::string args, expect;
    };
    const std::vector<Case> cases = {
        {"mesh " + scene + " -o " + dir / "m.png", "command line: error: --output: unknown mesh extension"},
        {"mesh " + scene + " -o " + out + " --resolution 8", "command line: error: --resolution: "},
        {"mesh " + scene + " -o " + out + " --resolution 1e9", "command line: error: --resolution: "},
        {"mesh " + scene + " -o " + out + " --size-mm -3", "command line: error: --size-mm: "},
        {"mesh " + scene + " -o " + out + " --min-island 2", "command line: error: --min-island: "},
        {"mesh " + scene + " -o " + dir / "v.vdb" + " --grids fog", "command line: error: --grids: expected sdf"},
        {"mesh " + scene + " -o " + out + " --grids sdf", "command line: error: --grids: only a .vdb"},
        {"mesh " + scene + " -o " + dir / "v.vdb" + " --size-mm 40", "command line: error: --size-mm: applies to"},
        {"mesh " + scene + " -o " + scene, "command line: error: --output: unknown mesh extension"},
        {"mesh " + scene + " -o " + out + " --set fractal.mu=[0,0]", "--set 1:1:12: error: fractal.mu: expected a list of 4 numbers"},
        {"mesh " + scene + " -o " + out + " --set camera.position=[0,0,3,9] --set camera.target=[0,0,0,9]",
         "s.yaml: error: camera: the camera's 3D slice holds no point"},
    };
    for (const auto& c : cases) {
        INFO(c.args);
        auto r = runJulia(c.args);
        INFO(r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find(c.expect) != std::string::npos);
        CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(out));
        CHECK_FALSE(std::filesystem::exists(dir / "v.vdb"));
    }
}

TEST_CASE("mesh: a cut plane's cap closes the slice", "[mesh][cut]") {
    // cut.plane1 removes dot(n, p) > 0.3 (n = z): the cap is flat, the mesh still closed.
    const Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\ncut:\n  plane1: {normal: [0, 0, 1, 0], offset: 0.3}\n");
    Sampled r = sampleAndMesh(s, 80);
    CHECK(badEdges(r.mesh) == 0);
    const double voxelVolume = double(r.stats.insideVoxels) * std::pow(r.stats.voxelSize, 3);
    CHECK(std::abs(r.meshStats.volume / voxelVolume - 1) < 0.03);
    // In world coordinates: nothing beyond the plane, and a cap on it.
    const SliceFrame fr = sliceFrame(s);
    double highest = -1e9;
    size_t onCap = 0;
    for (size_t v = 0; v < r.mesh.vertexCount(); ++v) {
        const float* p = &r.mesh.positions[v * 3];
        const double z = fr.point(p[0], p[1], p[2]).z;
        highest = std::max(highest, z);
        onCap += std::abs(z - 0.3) < 1e-3 * r.stats.voxelSize + 1e-6;
    }
    CHECK(highest < 0.3 + 0.01 * r.stats.voxelSize);
    CHECK(onCap > 100);
}

TEST_CASE("mesh: the same mesh on any number of threads", "[mesh]") {
    const Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\n");
    TriangleMesh first;
    for (int threads : {1, 3}) {
        SliceOptions so;
        so.resolution = 64;
        so.threads = threads;
        SliceStats st;
        auto level = sampleSlice(s, so, st);
        REQUIRE(level);
        MeshOptions mo;
        mo.threads = threads;
        MeshStats ms;
        TriangleMesh m = sliceMesh(*level, s, mo, ms);
        if (threads == 1) {
            first = std::move(m);
            continue;
        }
        CHECK(m.positions == first.positions);
        CHECK(m.normals == first.normals);
        CHECK(m.colors == first.colors);
        CHECK(m.triangles == first.triangles);
    }
}
