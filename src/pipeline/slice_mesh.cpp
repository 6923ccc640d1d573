#include "pipeline/slice_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <vector>

#include "core/error.h"
#include "fractal/boundary_field.h"
#include "fractal/queries.h"
#include "render/cuts.h"
#include "render/shading.h"
#include "render/tiles.h"
#include "scene/camera_frame.h"

namespace j4d {

namespace {

constexpr int B = LEVEL_SET_BLOCK;
constexpr int COARSE_CELLS = 64;  // per side of the certificate pass that finds the box

/// fn(i) for i = 0 .. n-1, `chunk` at a time, on the renderer's parallel idiom (render/tiles.h:
/// forTiles, which also tells ThreadSanitizer about TBB's hand-overs).
template <class Fn>
void forEach(int n, int chunk, int threads, Fn&& fn) {
    forTiles(n, 1, threads, nullptr, [&](int x0, int, int x1, int) {
        for (int i = x0; i < x1; ++i) fn(i);
    }, chunk);
}

/// The signed in-slice distance to what scene.cut keeps (positive on the removed side), and
/// whether p is removed; cut.remove: each removes any plane's side, overlap only every plane's.
double cutDistance(const CutSet& cuts, const SliceFrame& fr, const Vec4& p, bool& removed) {
    double each = -std::numeric_limits<double>::infinity(), all = std::numeric_limits<double>::infinity();
    bool anyRemoved = false, allRemoved = cuts.count > 0;
    for (int k = 0; k < cuts.count; ++k) {
        const auto& pl = cuts.planes[size_t(k)];
        const double raw = glm::dot(pl.normal, p) - pl.offset;
        const bool r = raw > 0;
        anyRemoved |= r;
        allRemoved &= r;
        const double a = glm::dot(pl.normal, fr.ex), b = glm::dot(pl.normal, fr.ey), c = glm::dot(pl.normal, fr.ez);
        const double g = std::sqrt(a * a + b * b + c * c);
        const double s = g > 1e-12 ? raw / g : (r ? 1e30 : -1e30);  // parallel to the slice: all or nothing
        each = std::max(each, s);
        all = std::min(all, s);
    }
    removed = cuts.overlap ? allRemoved : anyRemoved;
    return cuts.overlap ? all : each;
}

}  // namespace

SliceFrame sliceFrame(const Scene& scene) {
    const CameraFrame cf = cameraFrame(applyRotation(scene.camera));
    const Vec4 eye = applyRotation(scene.camera).position;
    SliceFrame fr;
    fr.centre = glm::dot(eye, cf.limbo) * cf.limbo;  // the origin projected into the slice
    fr.ex = cf.right;
    fr.ey = cf.forward;
    fr.ez = cf.up;
    return fr;
}

namespace {
bool insideSliceWith(const Scene& scene, const CutSet& cuts, const SliceFrame& frame, const Vec4& p,
                     double* distance = nullptr) {
    bool inside = false;
    if (!distance) {
        inside = insideSet(scene.fractal, p);
        if (cuts.count) {
            bool removed = false;
            cutDistance(cuts, frame, p, removed);
            inside &= !removed;
        }
        return inside;
    }
    double d = boundaryDistance(scene.fractal, p, inside);
    if (cuts.count) {
        bool removed = false;
        d = std::max(d, cutDistance(cuts, frame, p, removed));
        inside &= !removed;
    }
    *distance = d;
    return inside;
}
}  // namespace

bool insideSlice(const Scene& scene, const SliceFrame& frame, const Vec4& p, double* distance) {
    return insideSliceWith(scene, makeCutSet(scene.cut), frame, p, distance);
}

std::unique_ptr<LevelSet> sampleSlice(const Scene& scene, const SliceOptions& opt, SliceStats& st) {
    st = {};
    const SliceFrame fr = sliceFrame(scene);
    const FractalParams& f = scene.fractal;
    const CutSet cuts = makeCutSet(scene.cut);

    // 1. The box: coarse cells of the slice of the bounding ball that no certificate empties.
    const double bound = boundingRadius(f), off = glm::length(fr.centre);
    if (off >= bound) return nullptr;
    const double rho = std::sqrt(bound * bound - off * off), cell = 2 * rho / COARSE_CELLS;
    const double cellHalfDiag = cell * std::sqrt(3.0) / 2;
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    std::mutex boxMutex;
    forEach(COARSE_CELLS, 1, opt.threads, [&](int k) {
        std::array<double, 3> l{1e300, 1e300, 1e300}, h{-1e300, -1e300, -1e300};
        for (int j = 0; j < COARSE_CELLS; ++j)
            for (int i = 0; i < COARSE_CELLS; ++i) {
                const double c[3] = {-rho + (i + 0.5) * cell, -rho + (j + 0.5) * cell, -rho + (k + 0.5) * cell};
                if (std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) > rho + cellHalfDiag) continue;
                if (certifiedEmptyRadius(f, fr.point(c[0], c[1], c[2])) > cellHalfDiag) continue;
                for (int a = 0; a < 3; ++a) l[a] = std::min(l[a], c[a] - cell / 2), h[a] = std::max(h[a], c[a] + cell / 2);
            }
        std::lock_guard lock(boxMutex);
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], l[a]), hi[a] = std::max(hi[a], h[a]);
    });
    if (lo[0] > hi[0]) return nullptr;
    st.boxLo = lo;
    st.boxHi = hi;

    // 2. The grid: `resolution` voxels along the box's longest side, two outside voxels around it.
    constexpr int PAD = 2;
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    const double h = extent / opt.resolution;
    std::array<int, 3> n{}, nb{};
    std::array<double, 3> origin{};
    for (int a = 0; a < 3; ++a) {
        n[a] = int(std::ceil((hi[a] - lo[a]) / h)) + 1 + 2 * PAD;
        nb[a] = (n[a] + B - 1) / B;
        origin[a] = lo[a] - PAD * h;
    }
    st.voxels = n;
    st.voxelSize = h;
    auto level = std::make_unique<LevelSet>(h, origin, opt.bandVoxels);
    const float band = float(opt.bandVoxels * h), tiny = float(1e-4 * h);
    auto worldAt = [&](int x, int y, int z) {
        return fr.point(origin[0] + x * h, origin[1] + y * h, origin[2] + z * h);
    };

    // 3. The sweep. Layer j of the window holds z = B bz - 1 + j; each layer spans x, y from -1
    // to B nb (the voxels off the grid stay outside).
    constexpr int LAYERS = B + 2;
    const int W = nb[0] * B + 2, H = nb[1] * B + 2;
    const size_t layerSize = size_t(W) * H;
    std::vector<uint8_t> window(layerSize * LAYERS, 0);
    auto in = [&](int j, int x, int y) -> uint8_t& { return window[size_t(j) * layerSize + size_t(y + 1) * W + (x + 1)]; };
    std::atomic<uint64_t> insideVoxels{0}, skipped{0};

    // Membership of layers j0 .. LAYERS-1 of slab bz, chunk by chunk (B x B columns).
    auto fillLayers = [&](int bz, int j0) {
        const int z0 = B * bz - 1 + j0, z1 = B * bz - 1 + LAYERS;  // [z0, z1)
        forEach(nb[0] * nb[1], 4, opt.threads, [&](int c) {
            const int bx = c % nb[0], by = c / nb[0];
            const int x0 = bx * B, y0 = by * B;
            for (int j = j0; j < LAYERS; ++j)
                for (int y = y0; y < y0 + B; ++y)
                    for (int x = x0; x < x0 + B; ++x) in(j, x, y) = 0;
            const int xa = x0, xb = std::min(x0 + B, n[0]), ya = y0, yb = std::min(y0 + B, n[1]);
            const int za = std::max(z0, 0), zb = std::min(z1, n[2]);
            if (xa >= xb || ya >= yb || za >= zb) return;
            // The chunk's voxel centres lie within this ball: certified empty, nothing to iterate.
            const double cx = (xa + xb - 1) / 2.0, cy = (ya + yb - 1) / 2.0, cz = (za + zb - 1) / 2.0;
            const double reach = h * std::sqrt((xb - xa - 1) * (xb - xa - 1) + (yb - ya - 1) * (yb - ya - 1) +
                                               (zb - za - 1) * (zb - za - 1)) / 2;
            const Vec4 mid = fr.point(origin[0] + cx * h, origin[1] + cy * h, origin[2] + cz * h);
            if (certifiedEmptyRadius(f, mid) > reach * (1 + 1e-9)) {
                skipped.fetch_add(1, std::memory_order_relaxed);
                return;
            }
            uint64_t count = 0;
            for (int z = za; z < zb; ++z)
                for (int y = ya; y < yb; ++y)
                    for (int x = xa; x < xb; ++x) {
                        const bool v = insideSliceWith(scene, cuts, fr, worldAt(x, y, z));
                        in(z - (B * bz - 1), x, y) = v;
                        count += v;
                    }
            insideVoxels.fetch_add(count, std::memory_order_relaxed);
        });
    };

    struct Block {
        enum Kind : uint8_t { Outside, Inside, Mixed } kind = Outside;
        std::vector<float> values;
    };
    std::vector<Block> blocks(size_t(nb[0] * nb[1]));
    for (int bz = 0; bz < nb[2]; ++bz) {
        if (opt.cancel && opt.cancel->load()) throw Interrupted();
        if (bz == 0) {
            fillLayers(0, 0);
        } else {
            std::copy(window.begin() + std::ptrdiff_t(B * layerSize), window.end(), window.begin());
            fillLayers(bz, 2);
        }
        forEach(nb[0] * nb[1], 4, opt.threads, [&](int c) {
            const int bx = c % nb[0], by = c / nb[0];
            Block& blk = blocks[size_t(c)];
            blk.values.clear();
            bool anyIn = false, anyOut = false;
            for (int j = 0; j < LAYERS && !(anyIn && anyOut); ++j)
                for (int y = by * B - 1; y <= by * B + B; ++y)
                    for (int x = bx * B - 1; x <= bx * B + B; ++x) (in(j, x, y) ? anyIn : anyOut) = true;
            blk.kind = !anyIn ? Block::Outside : !anyOut ? Block::Inside : Block::Mixed;
            if (blk.kind != Block::Mixed) return;
            blk.values.resize(size_t(B) * B * B);
            for (int x = 0; x < B; ++x)
                for (int y = 0; y < B; ++y)
                    for (int z = 0; z < B; ++z) {
                        const int gx = bx * B + x, gy = by * B + y, gz = bz * B + z;
                        float v = band;
                        if (gx < n[0] && gy < n[1] && gz < n[2]) {
                            double d = 0;
                            const bool inside = insideSliceWith(scene, cuts, fr, worldAt(gx, gy, gz), &d);
                            v = std::clamp(float(d), -band, band);
                            v = inside ? std::min(v, -tiny) : std::max(v, tiny);
                        }
                        blk.values[size_t(blockOffset(x, y, z))] = v;
                    }
        });
        for (int c = 0; c < nb[0] * nb[1]; ++c) {
            const int x = (c % nb[0]) * B, y = (c / nb[0]) * B, z = bz * B;
            if (blocks[size_t(c)].kind == Block::Mixed) {
                level->addBlock(x, y, z, blocks[size_t(c)].values.data());
                ++st.leafBlocks;
            } else if (blocks[size_t(c)].kind == Block::Inside) {
                level->addInside(x, y, z);
                ++st.insideBlocks;
            }
        }
        if (opt.progress) opt.progress(bz + 1, nb[2]);
    }
    st.insideVoxels = insideVoxels.load();
    st.skippedChunks = skipped.load();
    st.gridBytes = level->memoryBytes();
    return level;
}

double meshVolume(const TriangleMesh& m) {
    double v = 0;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        const float* a = &m.positions[size_t(m.triangles[t * 3]) * 3];
        const float* b = &m.positions[size_t(m.triangles[t * 3 + 1]) * 3];
        const float* c = &m.positions[size_t(m.triangles[t * 3 + 2]) * 3];
        v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) +
              double(a[1]) * (double(b[2]) * c[0] - double(b[0]) * c[2]) +
              double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) / 6;
    }
    return v;
}

namespace {
Vec3 faceCross(const TriangleMesh& m, size_t t) {
    auto p = [&](int k) {
        const float* q = &m.positions[size_t(m.triangles[t * 3 + size_t(k)]) * 3];
        return Vec3(q[0], q[1], q[2]);
    };
    const Vec3 a = p(0);
    return glm::cross(p(1) - a, p(2) - a);
}

double linearToSrgb(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}

/// Keeps the triangles whose `keep` flag is set, and the vertices they use.
void compact(TriangleMesh& m, const std::vector<uint8_t>& keepTri) {
    std::vector<uint32_t> remap(m.vertexCount(), UINT32_MAX);
    std::vector<uint32_t> tris;
    std::vector<float> pos;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        if (!keepTri[t]) continue;
        for (int k = 0; k < 3; ++k) {
            uint32_t& r = remap[m.triangles[t * 3 + size_t(k)]];
            if (r == UINT32_MAX) {
                r = uint32_t(pos.size() / 3);
                const float* q = &m.positions[size_t(m.triangles[t * 3 + size_t(k)]) * 3];
                pos.insert(pos.end(), q, q + 3);
            }
            tris.push_back(r);
        }
    }
    m.positions = std::move(pos);
    m.triangles = std::move(tris);
}
}  // namespace

double meshArea(const TriangleMesh& m) {
    double a = 0;
    for (size_t t = 0; t < m.triangleCount(); ++t) a += glm::length(faceCross(m, t)) / 2;
    return a;
}

TriangleMesh sliceMesh(const LevelSet& levelSet, const Scene& scene, const MeshOptions& opt, MeshStats& st) {
    st = {};
    TriangleMesh m = levelSet.mesh();
    const size_t nv = m.vertexCount(), nt = m.triangleCount();

    // Parts: connected components over shared vertices (union-find), each with its volume.
    std::vector<uint32_t> parent(nv);
    std::iota(parent.begin(), parent.end(), 0u);
    auto root = [&](uint32_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t a = root(m.triangles[t * 3]);
        for (int k = 1; k < 3; ++k) {
            const uint32_t b = root(m.triangles[t * 3 + size_t(k)]);
            if (a != b) parent[b] = a;
        }
    }
    std::vector<double> partVolume(nv, 0);
    for (size_t t = 0; t < nt; ++t) {
        const Vec3 cr = faceCross(m, t);
        const float* a = &m.positions[size_t(m.triangles[t * 3]) * 3];
        partVolume[root(m.triangles[t * 3])] += glm::dot(Vec3(a[0], a[1], a[2]), cr) / 6;
    }
    double largest = 0;
    for (uint32_t v = 0; v < nv; ++v)
        if (parent[v] == v) {
            ++st.parts;
            largest = std::max(largest, std::abs(partVolume[v]));
        }
    if (opt.minIsland > 0) {
        std::vector<uint8_t> keep(nt);
        size_t removed = 0;
        for (uint32_t v = 0; v < nv; ++v)
            if (parent[v] == v && std::abs(partVolume[v]) < opt.minIsland * largest) ++removed;
        for (size_t t = 0; t < nt; ++t) keep[t] = std::abs(partVolume[root(m.triangles[t * 3])]) >= opt.minIsland * largest;
        st.partsRemoved = removed;
        if (removed) compact(m, keep);
    }
    std::vector<uint32_t>().swap(parent);
    std::vector<double>().swap(partVolume);

    // Normals: the gradient of the smooth field the renderer's gradient normals use
    // (fieldPotential), taken within the slice by central differences a quarter voxel apart; the
    // sum of the adjacent faces' area vectors where that gradient is degenerate or disagrees
    // with the faces (more than 90 degrees).
    std::vector<Vec3> acc(m.vertexCount(), Vec3(0));
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        const Vec3 cr = faceCross(m, t);
        for (int k = 0; k < 3; ++k) acc[m.triangles[t * 3 + size_t(k)]] += cr;
    }
    m.normals.resize(m.positions.size());
    {
        const SliceFrame fr = sliceFrame(scene);
        const double eps = 0.25 * levelSet.voxelSize();
        const CutSet cuts = makeCutSet(scene.cut);
        forEach(int(m.vertexCount()), 4096, opt.threads, [&](int vi) {
            const size_t v = size_t(vi);
            const double x = m.positions[v * 3], y = m.positions[v * 3 + 1], z = m.positions[v * 3 + 2];
            // On a cut face the plane is the surface: the faces' normal.
            bool onCap = false;
            if (cuts.count) {
                bool in = false, removed = false;
                const Vec4 p = fr.point(x, y, z);
                onCap = cutDistance(cuts, fr, p, removed) > boundaryDistance(scene.fractal, p, in);
            }
            auto g = [&](double a, double b, double c) { return fieldPotential(scene.fractal, fr.point(a, b, c)); };
            Vec3 grad(g(x + eps, y, z) - g(x - eps, y, z), g(x, y + eps, z) - g(x, y - eps, z),
                      g(x, y, z + eps) - g(x, y, z - eps));
            const double len = glm::length(grad), faceLen = glm::length(acc[v]);
            Vec3 nn = faceLen > 0 ? acc[v] / faceLen : Vec3(0, 0, 1);
            if (!onCap && std::isfinite(len) && len > 0 && glm::dot(grad, nn) > 0) {
                nn = grad / len;
                // The vertex onto the surface: one step of the signed estimate along the
                // normal, at most half a voxel (the mesher's vertex averages the crossings of
                // its voxel's edges, which leaves voxel-sized ripples on curved surfaces).
                if (opt.project) {
                    bool in = false;
                    const double dist = boundaryDistance(scene.fractal, fr.point(x, y, z), in);
                    const double step = std::clamp(dist, -0.5 * levelSet.voxelSize(), 0.5 * levelSet.voxelSize());
                    for (int c = 0; c < 3; ++c) m.positions[v * 3 + size_t(c)] = float(m.positions[v * 3 + size_t(c)] - step * nn[c]);
                }
            }
            for (int c = 0; c < 3; ++c) m.normals[v * 3 + size_t(c)] = float(nn[c]);
        });
    }

    // Colours: the surface colour the renderer gives that point (shading.coloring), as sRGB.
    if (opt.colors) {
        const SliceFrame fr = sliceFrame(scene);
        m.colors.resize(m.positions.size());
        forEach(int(m.vertexCount()), 4096, opt.threads, [&](int vi) {
            const size_t v = size_t(vi);
            uint64_t iters = 0;
            const Vec4 p = fr.point(m.positions[v * 3], m.positions[v * 3 + 1], m.positions[v * 3 + 2]);
            const Vec3 c = albedoAt(scene, p, iters);
            for (int k = 0; k < 3; ++k) m.colors[v * 3 + size_t(k)] = uint8_t(std::lround(linearToSrgb(c[k]) * 255));
        });
    }
    // Scale for printing: the longest side of the box becomes sizeMm.
    if (opt.sizeMm > 0 && m.vertexCount()) {
        float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
        for (size_t v = 0; v < m.vertexCount(); ++v)
            for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], m.positions[v * 3 + size_t(c)]),
                                         hi[c] = std::max(hi[c], m.positions[v * 3 + size_t(c)]);
        const double ext = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
        const float s = float(opt.sizeMm / ext);
        for (float& p : m.positions) p *= s;
    }

    st.volume = meshVolume(m);
    st.area = meshArea(m);
    return m;
}

}  // namespace j4d
