#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/check.h"
#include "core/clones.h"
#include "core/error.h"
#include "render/blur.h"
#include "render/lens.h"
#include "render/march.h"
#include "render/march_simd.h"
#include "render/pack_simd.h"
#include "render/sampling.h"
#include "render/shading.h"
#include "render/tiles.h"

namespace j4d {

namespace {

/// Whether any of d[0 .. n) is finite (a hit in a depth row): one pass with no early exit, which
/// the compiler vectorises (std::any_of's early exit kept it a loop of branches: 1.4% of a paper
/// frame).
J4D_VECTOR_CLONES
bool anyFinite(const float* d, int n) {
    uint32_t any = 0;
    for (int i = 0; i < n; ++i) {
        uint32_t bits;
        std::memcpy(&bits, d + i, sizeof bits);
        any |= uint32_t((bits & 0x7f800000u) != 0x7f800000u);  // exponent not all ones: finite
    }
    return any != 0;
}

struct DepthPass {
    Image& img;
    uint64_t iterations = 0;
    uint64_t hits = 0;
};

/// The packet marcher's parameters for a frame (the centres and the refinement samples share them).
PacketMarch makePacketMarch(const Scene& scene, const Camera& cam) {
    PacketMarch pm;
    pm.algebra = scene.fractal.algebra;
    for (int c = 0; c < 4; ++c) {
        pm.mu[c] = float(scene.fractal.mu[c]);
        pm.origin[c] = float(cam.eye[c]);
    }
    pm.maxIterations = scene.fractal.maxIterations;
    pm.bailout2 = float(scene.fractal.bailout * scene.fractal.bailout);
    pm.zResolution = scene.march.zResolution;
    pm.postSteps = scene.march.method == Method::Fixed ? 0 : scene.march.postSteps;
    pm.skipEmpty = scene.march.method == Method::Hybrid;
    return pm;
}

/// Whether a frame's rays go through the float packets: they decide escapes exactly up to
/// PACKET_MAX_BAILOUT; beyond, and for de, the double reference marches.
bool usePackets(const Scene& scene) {
    return scene.march.method != Method::DE && scene.fractal.bailout <= PACKET_MAX_BAILOUT;
}

/// The second kept stretches of rays (cut.remove: overlap, past the removed region), for the rays
/// whose first stretch missed (tHit = +inf) and have one (has2[i]): marched through the packets
/// on their own grid, without a cone start. A hit replaces tHit[i], cut[i] and clipBy[i].
uint64_t marchSecondSpans(const PacketMarch& pm, size_t n, const float* dx, const float* dy, const float* dz,
                          const float* dw, const KeptSpan* second, const uint8_t* has2, float* tHit, uint8_t* cut,
                          uint8_t* clipBy) {
    thread_local std::vector<float> x, y, z, w, a, b, t;
    thread_local std::vector<uint8_t> c;
    thread_local std::vector<size_t> owner;
    x.clear(), y.clear(), z.clear(), w.clear(), a.clear(), b.clear(), owner.clear();
    for (size_t i = 0; i < n; ++i) {
        if (!has2[i] || std::isfinite(tHit[i])) continue;
        x.push_back(dx[i]), y.push_back(dy[i]), z.push_back(dz[i]), w.push_back(dw[i]);
        a.push_back(float(second[i].t0)), b.push_back(float(second[i].t1));
        owner.push_back(i);
    }
    if (owner.empty()) return 0;
    t.assign(owner.size(), 0.0f);
    c.assign(owner.size(), 0);
    uint64_t iters = marchPacket(pm, owner.size(), x.data(), y.data(), z.data(), w.data(), a.data(), b.data(), nullptr,
                                 t.data(), c.data());
    for (size_t k = 0; k < owner.size(); ++k) {
        if (!std::isfinite(t[k])) continue;
        const size_t i = owner[k];
        tHit[i] = t[k], cut[i] = c[k], clipBy[i] = second[i].code;
    }
    return iters;
}

/// The depth pass's tiles: 256 cone blocks and 4096 rays a call keep the cone chains' and the
/// packet marcher's lanes and packets in flight busy. (A 32x32 tile's 64 cones filled the four
/// packets of 16 lanes exactly, so a lane whose chain ended early idled until the last one
/// did: callgrind at 1280x720 on AVX2, paper fig. 5, the cone pass 138.7M -> 121.4M
/// instructions and the frame 1.9% fewer; a 16x16 tile has 16 cones: one packet, nothing to
/// refill.)
constexpr int DEPTH_TILE = 64;

/// The refinement pass's tiles and batches: a few percent of the pixels are refined, so small
/// tiles would give the packets a handful of rays; 64x64 tiles and up to 1024 samples a batch
/// (64 pixels at 16 samples) fill them.
constexpr int REFINE_TILE = 64;
constexpr int REFINE_BATCH = 1024;
/// A blurred frame's batches are larger: their samples split over the blur slots' packets (one
/// per slot), which 1024 samples left a few rays each (the orbit's blurred frame -24% time).
constexpr int BLUR_BATCH = 4096;

/// |d - axis|^2 for unit d and axis: how far ray d leans out of a cone around axis.
double coneLean2(const Vec4& d, const Vec4& axis) {
    return 2.0 - 2.0 * glm::dot(d, axis);
}
/// The cone spread (march_simd.h: coneStart) that covers rays leaning out by at most sqrt(widest).
float coneSpread(double widest) {
    return float(std::sqrt(std::max(widest, 0.0)) * (1 + 1e-6));
}

/// One depth tile's rays, stretches and cone blocks (traceDepth), kept per thread: the rays that
/// can meet the set, packed in square blocks (PACK_BLOCK) so neighbouring lanes stay coherent,
/// one cone a block (render/pack_simd.h: packTileRays).
struct DepthTileScratch {
    static constexpr int MAXRAYS = DEPTH_TILE * DEPTH_TILE, MAXBLOCKS = MAXRAYS / (PACK_BLOCK * PACK_BLOCK);
    static constexpr size_t RAYS = MAXRAYS + PACK_SLACK;
    // The packed rays: direction, first stretch, depth found, where the cones start them.
    alignas(64) float dx[RAYS], dy[RAYS], dz[RAYS], dw[RAYS], t0[RAYS], t1[RAYS], th[RAYS], ts[RAYS];
    // The blocks' cones: axis, spread, interval, and where the set may begin.
    alignas(64) float cx[MAXBLOCKS], cy[MAXBLOCKS], cz[MAXBLOCKS], cw[MAXBLOCKS], spread[MAXBLOCKS], c0[MAXBLOCKS],
        c1[MAXBLOCKS], cOut[MAXBLOCKS];
    // The tile's primary rays, a row at a time (Camera::rowRays: ray(x, y)'s bits), and their
    // first stretches (rowIntervals where those are just the sphere clip: the same bits).
    alignas(64) double rx[RAYS], ry[RAYS], rz[RAYS], rw[RAYS], r0[RAYS], r1[RAYS];
    // Every block's cone axis, and the widest lean of the blocks kept (coneSpread's argument).
    double ax[MAXBLOCKS], ay[MAXBLOCKS], az[MAXBLOCKS], aw[MAXBLOCKS], wide[MAXBLOCKS];
    uint8_t rok[RAYS], rcode[RAYS], rtwo[RAYS];   // per tile ray: a stretch; who cut its near end; a second
    uint8_t cut[RAYS], clipBy[RAYS], has2[RAYS];  // per packed ray
    int32_t px[RAYS], py[RAYS], blockStart[MAXBLOCKS + 1];
    KeptSpan rsecond[MAXRAYS];  // cut.remove: overlap: the stretch past the removed region (rtwo)
    KeptSpan second[MAXRAYS];   // the same for the packed rays (has2)

    /// Packs the rays of tile [x0, x1) x [y0, y1), marches them and writes their hits into img's
    /// depth and cut buffers, counted into hits; returns f's applications.
    uint64_t march(const Camera& cam, const MarchSetup& setup, const PacketMarch& pm, int x0, int y0, int x1, int y1,
                   Image& img, uint64_t& hits) {
        const int tw = x1 - x0;
        const bool sphereOnly = sphereClipOnly(setup);
        for (int y = y0; y < y1; ++y) {
            const size_t row = size_t(y - y0) * size_t(tw);
            cam.rowRays(x0, y, tw, rx + row, ry + row, rz + row, rw + row);
            if (sphereOnly) {
                rowIntervals(setup, cam.eye, tw, rx + row, ry + row, rz + row, rw + row, r0 + row, r1 + row,
                             rok + row);
                continue;
            }
            for (size_t r = row; r < row + size_t(tw); ++r) {
                KeptSpan spans[2];
                const int count = rayIntervals(setup, cam.eye, Vec4(rx[r], ry[r], rz[r], rw[r]), spans);
                rok[r] = count > 0, rtwo[r] = count > 1;
                if (!count) continue;
                r0[r] = spans[0].t0, r1[r] = spans[0].t1, rcode[r] = spans[0].code;
                if (count > 1) rsecond[r] = spans[1];
            }
        }
        // The cone around each block: axis through its centre (its roots and divisions in a loop
        // of their own, where they overlap), spread to its widest kept ray.
        size_t all = 0;
        for (int by = y0; by < y1; by += PACK_BLOCK)
            for (int bx = x0; bx < x1; bx += PACK_BLOCK, ++all) {
                const int ex = std::min(bx + PACK_BLOCK, x1), ey = std::min(by + PACK_BLOCK, y1);
                const Vec4 a = glm::normalize(cam.toWorld(cam.screen(0.5 * (bx + ex - 1), 0.5 * (by + ey - 1))));
                ax[all] = a.x, ay[all] = a.y, az[all] = a.z, aw[all] = a.w;
            }
        TileRayRows rows;
        rows.x0 = x0, rows.y0 = y0, rows.x1 = x1, rows.y1 = y1;
        rows.dx = rx, rows.dy = ry, rows.dz = rz, rows.dw = rw, rows.t0 = r0, rows.t1 = r1, rows.ok = rok;
        rows.ax = ax, rows.ay = ay, rows.az = az, rows.aw = aw;
        PackedRays packed{dx, dy, dz, dw, t0, t1, px, py, blockStart, cx, cy, cz, cw, c0, c1, wide};
        packTileRays(rows, packed);
        const size_t n = packed.rays, blocks = packed.blocks;
        bool anySecond = false;
        if (sphereOnly) {
            std::fill_n(clipBy, n, CUT_NEAR);
            std::fill_n(has2, n, 0);
        } else {
            for (size_t i = 0; i < n; ++i) {
                const size_t r = size_t(py[i] - y0) * size_t(tw) + size_t(px[i] - x0);
                clipBy[i] = rcode[r], has2[i] = rtwo[r];
                if (rtwo[r]) second[i] = rsecond[r], anySecond = true;
            }
        }
        for (size_t i = 0; i < blocks; ++i) spread[i] = coneSpread(wide[i]);
        uint64_t iterations = 0;
        const float* tStart = nullptr;
        if (pm.skipEmpty && blocks) {
            iterations += coneStart(pm, blocks, cx, cy, cz, cw, spread, c0, c1, cOut);
            for (size_t b = 0; b < blocks; ++b) std::fill(ts + blockStart[b], ts + blockStart[b + 1], cOut[b]);
            tStart = ts;
        }
        iterations += marchPacket(pm, n, dx, dy, dz, dw, t0, t1, tStart, th, cut);
        if (anySecond) iterations += marchSecondSpans(pm, n, dx, dy, dz, dw, second, has2, th, cut, clipBy);
        for (size_t i = 0; i < n; ++i)
            if (std::isfinite(th[i])) {
                ++hits;
                img.depth[img.index(px[i], py[i])] = th[i];
                img.cut[img.index(px[i], py[i])] = cut[i] ? clipBy[i] : CUT_NONE;
            }
        return iterations;
    }
};

/// Cones over the square groups of `side` pixels of a tile: each cone's axis goes through its
/// square's centre and its spread reaches the widest ray added to it; chained before the finer
/// cones inside (the refinement's per-pixel cones), they start those past the empty space they
/// share. (The depth pass tried them too, over its 4x4 blocks: 4% fewer march iterations at
/// 720p and 12% at 4K, but 2-5% more time below 4K and 1% less at 4K, since a tile's 16 squares
/// fill a single packet; not kept.)
struct ConeLevel {
    static constexpr int MAX = 64;
    int x0 = 0, y0 = 0, side = 1, cols = 1, count = 0;
    Vec4 axis[MAX];
    double widest[MAX], lo[MAX], hi[MAX];
    alignas(64) float ax[MAX], ay[MAX], az[MAX], aw[MAX], spread[MAX], t0[MAX], t1[MAX], out[MAX];

    void start(const Camera& cam, int tx0, int ty0, int tx1, int ty1, int squareSide) {
        x0 = tx0, y0 = ty0, side = squareSide;
        cols = (tx1 - tx0 + side - 1) / side;
        count = cols * ((ty1 - ty0 + side - 1) / side);
        J4D_CHECK(count <= MAX);
        for (int k = 0; k < count; ++k) {
            const int gx = x0 + (k % cols) * side, gy = y0 + (k / cols) * side;
            const int ex = std::min(gx + side, tx1), ey = std::min(gy + side, ty1);
            axis[k] = glm::normalize(cam.toWorld(cam.screen(0.5 * (gx + ex - 1), 0.5 * (gy + ey - 1))));
            widest[k] = 0, lo[k] = INFINITY, hi[k] = 0;
        }
    }
    int of(int x, int y) const { return ((y - y0) / side) * cols + (x - x0) / side; }
    /// Ray d of square k meets the set's sphere on [a, b].
    void add(int k, const Vec4& d, double a, double b) {
        widest[k] = std::max(widest[k], coneLean2(d, axis[k]));
        lo[k] = std::min(lo[k], a), hi[k] = std::max(hi[k], b);
    }
    /// Chains every square's cone into out[]; returns f's applications.
    uint64_t chain(const PacketMarch& pm) {
        for (int k = 0; k < count; ++k) {
            const bool any = hi[k] > lo[k];  // no ray meets the sphere, or nothing is left to chain
            ax[k] = float(axis[k].x), ay[k] = float(axis[k].y), az[k] = float(axis[k].z), aw[k] = float(axis[k].w);
            spread[k] = coneSpread(widest[k]);
            t0[k] = any ? float(lo[k]) : 0.0f, t1[k] = any ? float(hi[k]) : 0.0f;
        }
        return coneStart(pm, size_t(count), ax, ay, az, aw, spread, t0, t1, out);
    }
};

/// Depth of every pixel. fixed, poststep and hybrid go through the packet marcher (float,
/// SIMD); de through the scalar reference (double).
DepthPass traceDepth(Image& out, const Scene& scene, const Camera& cam, const RenderOptions& opt) {
    // Every pixel's depth is written by its tile (in parallel), so nothing is cleared here.
    out.resize(scene.image.width, scene.image.height);
    DepthPass pass{out};
    MarchSetup setup = makeMarchSetup(scene);
    const bool packets = usePackets(scene);
    const PacketMarch pm = makePacketMarch(scene, cam);

    std::atomic<uint64_t> iters{0}, hits{0};
    forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
        uint64_t localIters = 0, localHits = 0;
        for (int y = y0; y < y1; ++y) {
            std::fill_n(&pass.img.depth[pass.img.index(x0, y)], x1 - x0, std::numeric_limits<float>::infinity());
            std::fill_n(&pass.img.cut[pass.img.index(x0, y)], x1 - x0, 0);
        }
        if (!packets) {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    RayHit h = marchRay(setup, cam.eye, cam.ray(x, y));
                    localIters += h.iterations;
                    if (h.hit) {
                        ++localHits;
                        pass.img.depth[pass.img.index(x, y)] = float(h.t);
                        pass.img.cut[pass.img.index(x, y)] = h.cut;  // the code: near clip or plane
                    }
                }
        } else {
            thread_local std::unique_ptr<DepthTileScratch> kept;  // some 400 KB: off the stack
            if (!kept) kept = std::make_unique<DepthTileScratch>();
            localIters += kept->march(cam, setup, pm, x0, y0, x1, y1, pass.img, localHits);
        }
        iters += localIters;
        hits += localHits;
    }, DEPTH_TILE);
    pass.iterations = iters;
    pass.hits = hits;
    return pass;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RenderStats makeStats(const Camera& cam, const DepthPass& pass, const RenderOptions& opt, uint64_t shadeIterations,
                      double marchSeconds, double seconds) {
    RenderStats s;
    s.width = cam.width;
    s.height = cam.height;
    s.rays = uint64_t(cam.width) * cam.height;
    s.samples = s.rays;
    s.hits = pass.hits;
    s.marchIterations = pass.iterations;
    s.iterations = pass.iterations + shadeIterations;
    s.threads = opt.threads;
    s.marchSeconds = marchSeconds;
    s.seconds = seconds;
    return s;
}

}  // namespace

Image renderDepth(const Scene& scene, const RenderOptions& opt, RenderStats* stats) {
    auto start = std::chrono::steady_clock::now();
    Camera cam = makeCamera(scene.camera, scene.image.width, scene.image.height);
    Image img;
    DepthPass pass = traceDepth(img, scene, cam, opt);
    double seconds = secondsSince(start);
    if (stats) *stats = makeStats(cam, pass, opt, 0, seconds, seconds);
    for (size_t i = 0; i < img.depth.size(); ++i) {
        std::fill_n(&img.rgba[i * 4], 3, 0.0f);
        img.rgba[i * 4 + 3] = std::isfinite(img.depth[i]) ? 1.0f : 0.0f;
    }
    return img;
}

Image render(const Scene& scene, const RenderOptions& opt, RenderStats* stats) {
    Image img;
    renderInto(img, scene, opt, stats);
    return img;
}

const std::vector<std::string>& passChannels() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v = {"N.x", "N.y", "N.z", "N.w", "P.x", "P.y", "P.z", "P.w"};
        for (const auto& n : shadePassChannels()) v.push_back(n);
        return v;
    }();
    return names;
}

const std::vector<std::string>& motionVectorChannels() {
    static const std::vector<std::string> names = {"Vector.X", "Vector.Y", "Vector.Z", "Vector.W"};
    return names;
}

namespace {

/// The motion vectors (motionVectorChannels) into aux channels [at, at + 4) of every pixel: where
/// the cameras of the previous and the next frame see its nearest hit (P, written by then).
void writeMotionVectors(Image& img, const Scene& scene, const Camera& cam, const std::function<Scene(double)>& at,
                        size_t channel) {
    const Camera prev = makeCamera(at(-1).camera, cam.width, cam.height);
    const Camera next = makeCamera(at(1).camera, cam.width, cam.height);
    (void)scene;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            float* aux = img.auxPixel(x, y) + channel;
            std::fill_n(aux, 4, 0.0f);
            if (!std::isfinite(img.depth[img.index(x, y)])) continue;
            const float* p = img.auxPixel(x, y) + 4;  // P.x .. P.w
            const Vec4 point(p[0], p[1], p[2], p[3]);
            double hx, hy, ax, ay, bx, by;
            if (!projectPoint(cam, point, hx, hy)) continue;
            // Blender's raster y runs up the image; ours runs down the rows.
            if (projectPoint(prev, point, ax, ay)) aux[0] = float(hx - ax), aux[1] = float(ay - hy);
            if (projectPoint(next, point, bx, by)) aux[2] = float(bx - hx), aux[3] = float(hy - by);
        }
}

/// The normal of a cut face: -forward for the near clip, the plane's unit normal (which faces
/// the eye, since the plane raised the ray's near end) for a cut plane.
Vec4 cutNormal(const CutSet& cuts, const Camera& cam, uint8_t code) {
    return code == CUT_NEAR ? -cam.forward : cuts.capNormal(code);
}

constexpr int NP_CHANNELS = 8;  // N.x .. N.w, P.x .. P.w ahead of the shading passes in Image::aux

void writeNP(float* aux, const Vec4& n, const Vec4& p) {
    for (int c = 0; c < 4; ++c) aux[c] = float(n[c]), aux[4 + c] = float(p[c]);
}

/// The refinement pass: every pixel marked in `refine` gets image.samples new samples (see
/// render/sampling.h), traced through the same packet marcher as the centres (a pixel's samples
/// form one cone block) and shaded with gradient normals (depth-buffer normals do not exist
/// between pixel centres). Only marked pixels are written, so tiles never race.
struct Refiner {
    const Scene& scene;
    const Camera& cam;
    const ShadingContext& ctx;
    const MarchSetup setup;
    PacketMarch pm;
    Image& img;
    const std::vector<uint8_t>& refine;
    const bool passes;
    const int samples;
    const size_t passCount;
    /// What a group of samples shares: the frame's (view 0) or a blur slot's (view 1 + slot).
    struct View {
        const Scene* scene;
        const Camera* cam;
        const ShadingContext* ctx;
        const MarchSetup* setup;
        PacketMarch pm;
    };
    std::vector<View> views;
    const BlurFrame* blur = nullptr;
    const uint8_t* blurred = nullptr;  // per pixel: 1 = its samples take the blur slots

    Refiner(const Scene& s, const Camera& c, const ShadingContext& sc, Image& im, const std::vector<uint8_t>& r,
            bool withPasses, const BlurFrame* blurFrame = nullptr, const uint8_t* blurMarks = nullptr)
        : scene(s),
          cam(c),
          ctx(sc),
          setup(makeMarchSetup(s)),
          pm(makePacketMarch(s, c)),
          img(im),
          refine(r),
          passes(withPasses),
          samples(s.image.samples),
          passCount(shadePassChannels().size()) {
        views.push_back({&scene, &cam, &ctx, &setup, pm});
        if (blurFrame && blurFrame->active() && blurMarks) {
            blur = blurFrame, blurred = blurMarks;
            for (const auto& v : blur->views)
                views.push_back({&v->scene, &v->cam, v->ctx.get(), &v->setup, makePacketMarch(v->scene, v->cam)});
        }
    }

    /// One traced and shaded sample.
    struct Sample {
        Vec4 dir;
        uint8_t view = 0;   // into views
        uint8_t square = 0;  // the pixel's 8x8 square in its tile (blur slots' cones)
        double t = INFINITY;  // +inf: missed
        uint8_t cut = CUT_NONE;  // hit at t = near: who cut the set there (render/march.h)
        Vec3 color{0};
        Vec4 normal{0}, point{0};
    };

    /// Traces and shades the samples at `slots` (indices into `smp`, whose dir is set); passes
    /// go to pass[slot * passCount ...]. Returns the applications of f spent.
    uint64_t trace(const int* slots, int count, const int* blockOfSlot, const float* coneOut, Sample* smp, float* pass,
                   uint64_t& secondary) const {
        if (views.size() == 1) return traceView(views[0], slots, count, blockOfSlot, coneOut, smp, pass, secondary);
        // The samples by view (a counting sort keeps each view's in order): one packet run each.
        constexpr int V = BLUR_SLOTS + 1;
        int start[V + 1] = {};
        int order[BLUR_BATCH];
        for (int i = 0; i < count; ++i) ++start[smp[slots[i]].view + 1];
        for (int v = 0; v < V; ++v) start[v + 1] += start[v];
        int fill[V];
        std::copy_n(start, V, fill);
        for (int i = 0; i < count; ++i) order[fill[smp[slots[i]].view]++] = slots[i];
        uint64_t iters = 0;
        // Through a lens alone the slots differ only in their eyes (the scene and the camera's
        // axes are the frame's), so their hits are shaded together, in full packets.
        const bool lensOnly = !blur->motion;
        for (int v = 0; v < V; ++v)
            if (start[v + 1] > start[v])
                iters += traceView(views[size_t(v)], order + start[v], start[v + 1] - start[v], blockOfSlot,
                                   v == 0 ? coneOut : nullptr, smp, pass, secondary, v > 0, !lensOnly);
        if (lensOnly) iters += shadeView(views[0], order, count, smp, pass, secondary);
        return iters;
    }

    /// trace() for samples of one view.
    /// With groupCone, one cone around all the samples (a blur slot's, from its own eye) starts them.
    uint64_t traceView(const View& view, const int* slots, int count, const int* blockOfSlot, const float* coneOut,
                       Sample* smp, float* pass, uint64_t& secondary, bool groupCone = false,
                       bool shade = true) const {
        constexpr int MAXRAYS = BLUR_BATCH;
        const Camera& vcam = *view.cam;
        const MarchSetup& vsetup = *view.setup;
        alignas(64) float dx[MAXRAYS], dy[MAXRAYS], dz[MAXRAYS], dw[MAXRAYS], t0[MAXRAYS], t1[MAXRAYS], ts[MAXRAYS],
            th[MAXRAYS];
        int slotOf[MAXRAYS];
        uint8_t cut[MAXRAYS], clipBy[MAXRAYS], has2[MAXRAYS];
        // cut.remove: overlap: the stretch past the removed region. Kept per thread: KeptSpan's
        // default initialisers would clear 24 KB a batch, cut or not.
        thread_local std::vector<KeptSpan> seconds(MAXRAYS);
        KeptSpan* second = seconds.data();
        bool anySecond = false;
        uint64_t iters = 0;
        if (!usePackets(*view.scene)) {
            for (int i = 0; i < count; ++i) {
                Sample& sm = smp[slots[i]];
                RayHit h = marchRay(vsetup, vcam.eye, sm.dir);
                iters += h.iterations;
                sm.t = h.hit ? h.t : INFINITY;
                sm.cut = h.hit ? h.cut : CUT_NONE;
            }
        } else {
            // Rays that can meet the set; each starts where its pixel's cone chain ended.
            size_t n = 0;
            for (int i = 0; i < count; ++i) {
                Sample& sm = smp[slots[i]];
                sm.t = INFINITY;
                sm.cut = CUT_NONE;
                const Vec4& d = sm.dir;
                KeptSpan spans[2];
                const int spanCount = rayIntervals(vsetup, vcam.eye, d, spans);
                if (!spanCount) continue;
                const double a = spans[0].t0, e = spans[0].t1;
                clipBy[n] = spans[0].code;
                has2[n] = spanCount > 1;
                if (spanCount > 1) second[n] = spans[1], anySecond = true;
                dx[n] = float(d.x), dy[n] = float(d.y), dz[n] = float(d.z), dw[n] = float(d.w);
                t0[n] = float(a), t1[n] = float(e);
                if (coneOut) ts[n] = coneOut[blockOfSlot[slots[i]]];
                slotOf[n] = slots[i];
                ++n;
            }
            if (n && groupCone && view.pm.skipEmpty) {
                // A blur slot's samples share its eye: one cone around those of each 8x8 square
                // (a square's pixels share their slots, render/lens.h), all chained at once.
                constexpr int SQUARES = (REFINE_TILE / 8) * (REFINE_TILE / 8);
                Vec4 sum[SQUARES];
                double lo[SQUARES], hi[SQUARES], widest[SQUARES];
                int coneOf[SQUARES], cones = 0;
                std::fill_n(coneOf, SQUARES, -1);
                for (size_t i = 0; i < n; ++i) {
                    const int q = smp[slotOf[i]].square;
                    if (coneOf[q] < 0) {
                        coneOf[q] = cones++;
                        sum[q] = Vec4(0), lo[q] = INFINITY, hi[q] = 0, widest[q] = 0;
                    }
                    sum[q] += Vec4(dx[i], dy[i], dz[i], dw[i]);
                    lo[q] = std::min(lo[q], double(t0[i])), hi[q] = std::max(hi[q], double(t1[i]));
                }
                for (int q = 0; q < SQUARES; ++q)
                    if (coneOf[q] >= 0) sum[q] = glm::normalize(sum[q]);
                for (size_t i = 0; i < n; ++i) {
                    const int q = smp[slotOf[i]].square;
                    widest[q] = std::max(widest[q], coneLean2(Vec4(dx[i], dy[i], dz[i], dw[i]), sum[q]));
                }
                alignas(64) float ax[SQUARES], ay[SQUARES], az[SQUARES], aw[SQUARES], sp[SQUARES], a0[SQUARES],
                    a1[SQUARES], out[SQUARES];
                for (int q = 0; q < SQUARES; ++q) {
                    const int c = coneOf[q];
                    if (c < 0) continue;
                    ax[c] = float(sum[q].x), ay[c] = float(sum[q].y), az[c] = float(sum[q].z), aw[c] = float(sum[q].w);
                    sp[c] = coneSpread(widest[q] + 1e-6);  // the float directions' rounding
                    a0[c] = float(lo[q]), a1[c] = float(hi[q]);
                }
                iters += coneStart(view.pm, size_t(cones), ax, ay, az, aw, sp, a0, a1, out);
                for (size_t i = 0; i < n; ++i) ts[i] = out[coneOf[smp[slotOf[i]].square]];
                coneOut = ts;  // not null: ts is filled
            }
            if (n) {
                iters += marchPacket(view.pm, n, dx, dy, dz, dw, t0, t1, coneOut ? ts : nullptr, th, cut);
                if (anySecond) iters += marchSecondSpans(view.pm, n, dx, dy, dz, dw, second, has2, th, cut, clipBy);
                for (size_t i = 0; i < n; ++i)
                    if (std::isfinite(th[i]))
                        smp[slotOf[i]].t = th[i], smp[slotOf[i]].cut = cut[i] ? clipBy[i] : CUT_NONE;
            }
        }
        if (!shade) return iters;
        return iters + shadeView(view, slots, count, smp, pass, secondary);
    }

    /// Shades the traced samples at `slots` with view's scene and camera axes (each hit at its
    /// own view's eye + t dir). Returns the applications of f spent.
    uint64_t shadeView(const View& view, const int* slots, int count, Sample* smp, float* pass,
                       uint64_t& secondary) const {
        constexpr int MAXRAYS = BLUR_BATCH;
        const Camera& vcam = *view.cam;
        const MarchSetup& vsetup = *view.setup;
        const ShadingContext& vctx = *view.ctx;
        uint64_t iters = 0;
        // The hits are shaded in one batch (shadow rays and AO taps in SIMD packets).
        // Kept per thread: a batch's inputs and results are some 200 KB, too much for a worker's stack.
        thread_local std::vector<ShadeInput> inputs(MAXRAYS);
        thread_local std::vector<ShadeResult> results(MAXRAYS);
        int hitSlot[MAXRAYS], hits = 0;
        uint8_t needNormal[MAXRAYS];
        for (int i = 0; i < count; ++i) {
            Sample& sm = smp[slots[i]];
            if (!std::isfinite(sm.t)) {
                sm.color = missColor(vctx, sm.dir);
                if (passes) std::fill_n(pass + size_t(slots[i]) * passCount, passCount, 0.0f);
                continue;
            }
            ShadeInput& in = inputs[hits];
            in.point = views[sm.view].cam->eye + sm.t * sm.dir;
            in.dir = sm.dir;
            in.t = sm.t;
            // The cut face's normal (the near clip's or the plane's) where it cuts, as for the centres.
            in.normal = sm.cut ? cutNormal(vsetup.cuts, vcam, sm.cut) : -vcam.forward;
            needNormal[hits] = !sm.cut;
            hitSlot[hits++] = slots[i];
        }
        gradientNormals(view.scene->fractal, vcam, inputs.data(), size_t(hits), needNormal, iters);
        shadeHits(vctx, inputs.data(), size_t(hits), results.data());
        for (int k = 0; k < hits; ++k) {
            Sample& sm = smp[hitSlot[k]];
            const ShadeResult& r = results[k];
            iters += r.iterations;
            secondary += r.secondary;
            sm.color = r.color, sm.normal = inputs[k].normal, sm.point = inputs[k].point;
            if (passes) writeShadePasses(r, pass + size_t(hitSlot[k]) * passCount);
        }
        return iters;
    }

    /// Whether the first-stage samples [0, k) of a pixel and its centre (colour c, depth t)
    /// disagree (the sense of needsRefinement within the pixel).
    /// A blurred pixel's samples see the surface at other times and from other eyes, where its
    /// depth moves by itself: they compare hit or miss and colour only (`depth` false).
    bool disagree(const Sample* smp, int k, const float* c, float t, bool depth = true) const {
        const bool hit = std::isfinite(t);
        const double jump = REFINE_DEPTH_FOOTPRINTS * (hit ? t : 0) * 2.0 * cam.tanHalfFov / cam.height;
        for (int s = 0; s < k; ++s) {
            if (std::isfinite(smp[s].t) != hit) return true;
            if (depth && hit && std::abs(smp[s].t - t) > jump) return true;
            for (int ch = 0; ch < 3; ++ch)
                if (std::abs(std::sqrt(std::clamp(float(smp[s].color[ch]), 0.0f, 1.0f)) -
                             std::sqrt(std::clamp(c[ch], 0.0f, 1.0f))) > float(REFINE_CONTRAST))
                    return true;
        }
        return false;
    }

    /// Refines the marked pixels of one tile; returns the applications of f spent and adds the
    /// samples traced to `traced`, the shadow rays and occlusion taps to `secondary`.
    uint64_t tile(int x0, int y0, int x1, int y1, uint64_t& traced, uint64_t& secondary) const {
        constexpr int MAXRAYS = BLUR_BATCH;
        const int S = samples, first = firstStage(S);
        const int perBatch = std::max(1, (blur ? BLUR_BATCH : REFINE_BATCH) / S);
        thread_local std::vector<Sample> samplesKept(MAXRAYS);  // some 150 KB: not on a worker's stack
        Sample* smp = samplesKept.data();
        SampleOffset offsets[MAXRAYS];
        int slots[MAXRAYS], blockOfSlot[MAXRAYS], bx[MAXRAYS], by[MAXRAYS], taken[MAXRAYS];
        Vec4 axes[MAXRAYS];
        alignas(64) float cx[MAXRAYS], cy[MAXRAYS], cz[MAXRAYS], cw[MAXRAYS], spread[MAXRAYS], c0[MAXRAYS], c1[MAXRAYS],
            cOut[MAXRAYS];
        std::vector<float> pass(passes ? MAXRAYS * passCount : 0);
        uint64_t iters = 0;
        static_assert((REFINE_TILE / 8) * (REFINE_TILE / 8) <= ConeLevel::MAX, "a refinement tile's 8x8 squares");
        thread_local ConeLevel squares;  // some 5 KB
        int squareOf[MAXRAYS];
        bool blurPx[MAXRAYS];

        auto flush = [&](int batch) {
            int count = 0;
            for (int b = 0; b < batch; ++b) {
                axes[b] = glm::normalize(cam.toWorld(cam.screen(bx[b], by[b])));
                pixelSamples(bx[b], by[b], S, scene.image.filter, offsets + b * S);
                blurPx[b] = blurred && blurred[img.index(bx[b], by[b])];
                // A motion-blurred detail pixel's first stage is two samples, in opposite halves
                // of the shutter (render/lens.h): where they agree with the centre, the surface
                // moves smoothly under it and they are its value (the orbit's blurred frame -21%
                // iterations against four). A lens spreads in two dimensions: four, as for detail.
                const int k0 = blurPx[b] && first == 4 && !blur->lens &&
                                       Refine(refine[img.index(bx[b], by[b])]) == Refine::Detail
                                   ? 2
                                   : first;
                for (int s = 0; s < S; ++s) {
                    const int slot = b * S + s;
                    const SampleOffset& o = offsets[slot];
                    if (blurPx[b]) {
                        // Its own time and lens point: the slot's scene and camera (render/lens.h).
                        const int k = blurSlot(bx[b], by[b], s, S);
                        smp[slot].view = uint8_t(1 + k);
                        smp[slot].square = uint8_t(((by[b] - y0) / 8) * (REFINE_TILE / 8) + (bx[b] - x0) / 8);
                        smp[slot].dir = blurRay(*blur->views[size_t(k)], bx[b] + o.dx, by[b] + o.dy);
                    } else {
                        smp[slot].view = 0;
                        smp[slot].dir = glm::normalize(cam.toWorld(cam.screen(bx[b] + o.dx, by[b] + o.dy)));
                    }
                    blockOfSlot[slot] = b;
                    if (s < k0) slots[count++] = slot;
                }
                taken[b] = k0;
            }
            // One cone per pixel around all of its samples, chained once for both stages, after a
            // cone per 8x8 square around the samples of the batch's pixels in it (ConeLevel: each
            // pixel's chain starts where its square's ended). Iterations of the default
            // frame -0.7%, at 4K -1.7%; render time at 1 thread -4% at 720p (16x16 squares: fewer
            // iterations saved).
            const float* coneOut = nullptr;
            if (pm.skipEmpty && usePackets(scene)) {
                squares.start(cam, x0, y0, x1, y1, 8);
                int cones = 0;
                for (int b = 0; b < batch; ++b) {
                    double widest = 0, lo = INFINITY, hi = 0;
                    const int square = squares.of(bx[b], by[b]);
                    // A blurred pixel's rays start elsewhere than the frame's eye: no cone for it.
                    for (int s = 0; s < (blurPx[b] ? 0 : S); ++s) {
                        const Vec4& d = smp[b * S + s].dir;
                        double a, e;
                        if (!rayInterval(setup, cam.eye, d, a, e)) continue;
                        widest = std::max(widest, coneLean2(d, axes[b]));
                        lo = std::min(lo, a), hi = std::max(hi, e);
                        squares.add(square, d, a, e);
                    }
                    squareOf[b] = square;
                    if (!(hi > lo)) lo = hi = 0;  // no sample meets the set's sphere: nothing to chain
                    cx[b] = float(axes[b].x), cy[b] = float(axes[b].y), cz[b] = float(axes[b].z),
                    cw[b] = float(axes[b].w);
                    spread[b] = coneSpread(widest);
                    c0[b] = float(lo), c1[b] = float(hi);
                    ++cones;
                }
                if (batch > 1) {
                    iters += squares.chain(pm);
                    for (int b = 0; b < batch; ++b) c0[b] = std::min(std::max(c0[b], squares.out[squareOf[b]]), c1[b]);
                }
                iters += coneStart(pm, size_t(cones), cx, cy, cz, cw, spread, c0, c1, cOut);
                coneOut = cOut;
            }
            iters += trace(slots, count, blockOfSlot, coneOut, smp, pass.data(), secondary);
            if (first < S) {
                count = 0;
                for (int b = 0; b < batch; ++b) {
                    const size_t i = img.index(bx[b], by[b]);
                    if (Refine(refine[i]) == Refine::Detail &&
                        !disagree(smp + b * S, taken[b], &img.rgba[i * 4], img.depth[i], !blurPx[b]))
                        continue;
                    for (int s = taken[b]; s < S; ++s) slots[count++] = b * S + s;
                    taken[b] = S;
                }
                iters += trace(slots, count, blockOfSlot, coneOut, smp, pass.data(), secondary);
            }
            for (int b = 0; b < batch; ++b) {
                const int k = taken[b];
                traced += uint64_t(k);
                Vec3 color(0);
                int hits = 0;
                const Sample* nearest = nullptr;
                for (int s = 0; s < k; ++s) {
                    const Sample& sm = smp[b * S + s];
                    color += sm.color;
                    if (!std::isfinite(sm.t)) continue;
                    ++hits;
                    if (!nearest || sm.t < nearest->t) nearest = &sm;
                }
                float* px = img.pixel(bx[b], by[b]);
                const double inv = 1.0 / k;
                px[0] = float(color.r * inv), px[1] = float(color.g * inv), px[2] = float(color.b * inv);
                px[3] = float(hits * inv);
                img.depth[img.index(bx[b], by[b])] = nearest ? float(nearest->t) : INFINITY;
                if (passes) {
                    float* aux = img.auxPixel(bx[b], by[b]);
                    if (nearest)
                        writeNP(aux, nearest->normal, nearest->point);
                    else
                        std::fill_n(aux, NP_CHANNELS, 0.0f);
                    for (size_t c = 0; c < passCount; ++c) {
                        double sum = 0;
                        for (int s = 0; s < k; ++s) sum += pass[size_t(b * S + s) * passCount + c];
                        aux[NP_CHANNELS + c] = float(sum * inv);
                    }
                }
            }
        };

        int batch = 0;
        auto add = [&](int x, int y) {
            if (!refine[img.index(x, y)]) return;
            bx[batch] = x, by[batch] = y;
            if (++batch == perBatch) flush(batch), batch = 0;
        };
        if (blur) {
            // 8x8 squares in turn: a batch's samples of one blur slot then lie close together.
            for (int sy = y0; sy < y1; sy += 8)
                for (int sx = x0; sx < x1; sx += 8)
                    for (int y = sy; y < std::min(y1, sy + 8); ++y)
                        for (int x = sx; x < std::min(x1, sx + 8); ++x) add(x, y);
        } else {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) add(x, y);
        }
        if (batch) flush(batch);
        return iters;
    }
};

}  // namespace

void renderInto(Image& out, const Scene& given, const RenderOptions& opt, RenderStats* stats) {
    // image.background: transparent renders the misses as 0, so each pixel's RGB is its hits'
    // colour times its coverage A: premultiplied, with no background to add under an "over".
    std::optional<Scene> clear;
    if (given.image.background == ImageBackground::Transparent) {
        clear = given;
        clear->shading.background = BackgroundParams{{0, 0, 0}, {0, 0, 0}};
    }
    const Scene& scene = clear ? *clear : given;
    auto start = std::chrono::steady_clock::now();
    Camera cam = makeCamera(scene.camera, scene.image.width, scene.image.height);
    if (opt.passes && opt.sceneAt) {
        std::vector<std::string> names = passChannels();
        for (const auto& n : motionVectorChannels()) names.push_back(n);
        out.setAux(names);
    } else {
        out.setAux(opt.passes ? passChannels() : std::vector<std::string>{});
    }
    DepthPass pass = traceDepth(out, scene, cam, opt);
    double marchSeconds = secondsSince(start);
    Image& img = pass.img;
    const ShadingContext ctx(scene, cam);
    const Normals normals = scene.shading.normals;
    const CutSet cuts = makeCutSet(scene.cut);
    const bool passes = opt.passes;
    const size_t passCount = shadePassChannels().size();
    const bool flatBackground = evenBackground(scene.shading);
    std::atomic<uint64_t> shadeIters{0}, secondary{0};
    // Refinement marks (more samples where the centres disagree with their neighbours). Kept per
    // calling thread (frame loops render one frame after another); the tiles run on other
    // threads, so they must see it through this reference, not by its name.
    static thread_local std::vector<uint8_t> kept;
    std::vector<uint8_t>& refine = kept;
    const bool refining = scene.image.samples > 1, adaptive = scene.image.adaptive == Toggle::On;
    if (refining) refine.resize(size_t(cam.width) * cam.height);
    // A shading tile marks the pixels whose whole neighbourhood it holds, while its colours are in
    // cache; the one-pixel ring along its inner edges waits until every tile is shaded.
    auto interior = [&](int x0, int y0, int x1, int y1) {
        return std::array<int, 4>{x0 ? x0 + 1 : 0, y0 ? y0 + 1 : 0, x1 < cam.width ? x1 - 1 : x1,
                                  y1 < cam.height ? y1 - 1 : y1};
    };
    // A pixel whose centre ray missed: the background, transparent, and no passes.
    auto writeMiss = [&](int x, int y, const Vec3& bg) {
        float* px = img.pixel(x, y);
        px[0] = float(bg.r), px[1] = float(bg.g), px[2] = float(bg.b);
        px[3] = 0.0f;
        if (passes) std::fill_n(img.auxPixel(x, y), NP_CHANNELS + passCount, 0.0f);
    };
    // The centre samples of a tile: the depth contract's rays, shaded.
    auto shadeTile = [&](int x0, int y0, int x1, int y1, uint64_t& localIters, uint64_t& localSecondary) {
        const TileRays rays(cam, x0, y0, x1, y1);
        // The tile's hits are shaded together (shadow rays and AO taps in SIMD packets), from
        // scratch kept per thread (a tile's inputs and results are some 250 KB).
        thread_local std::vector<ShadeInput> inputs;
        thread_local std::vector<std::pair<int, int>> where;
        thread_local std::vector<uint8_t> needNormal;
        thread_local std::vector<ShadeResult> results;
        inputs.clear(), where.clear(), needNormal.clear();
        Vec3 rowNormals[SHADE_TILE];  // ZBuffer4: a row's depth normals at once (depthNormalsRow)
        for (int y = y0; y < y1; ++y) {
            if (normals == Normals::ZBuffer4) {
                const float* d = &img.depth[img.index(x0, y)];
                if (anyFinite(d, x1 - x0))
                    depthNormalsRow(img, cam, rays, y, x0, x1, rowNormals);
            }
            for (int x = x0; x < x1; ++x) {
                double t = img.depth[img.index(x, y)];
                if (!std::isfinite(t)) {
                    // An even background needs no direction.
                    const Vec3 bg =
                        flatBackground ? ctx.scene.shading.background.top : missColor(ctx, cam.toWorld(rays(x, y)));
                    writeMiss(x, y, bg);
                    continue;
                }
                Vec4 dir = cam.toWorld(rays(x, y));
                ShadeInput in;
                in.point = cam.eye + t * dir;
                in.dir = dir;
                in.t = t;
                const uint8_t cut = img.cut[img.index(x, y)];
                if (cut)
                    in.normal = cutNormal(cuts, cam, cut);  // the cut face: the clip's or the plane's normal
                else if (normals == Normals::ZBuffer4)
                    in.normal = cam.toWorld(rowNormals[x - x0]);
                else if (normals != Normals::Gradient)
                    in.normal = cam.toWorld(depthNormal(img, cam, rays, x, y, normals));
                needNormal.push_back(!cut && normals == Normals::Gradient);
                inputs.push_back(in);
                where.push_back({x, y});
            }
        }
        if (normals == Normals::Gradient)
            gradientNormals(scene.fractal, cam, inputs.data(), inputs.size(), needNormal.data(), localIters);
        results.resize(inputs.size());
        shadeHits(ctx, inputs.data(), inputs.size(), results.data());
        for (size_t i = 0; i < inputs.size(); ++i) {
            const ShadeResult& r = results[i];
            auto [x, y] = where[i];
            float* px = img.pixel(x, y);
            localIters += r.iterations;
            localSecondary += r.secondary;
            px[0] = float(r.color.r), px[1] = float(r.color.g), px[2] = float(r.color.b), px[3] = 1.0f;
            if (passes) {
                float* aux = img.auxPixel(x, y);
                writeNP(aux, inputs[i].normal, inputs[i].point);
                writeShadePasses(r, aux + NP_CHANNELS);
            }
        }
    };
    forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
        uint64_t localIters = 0, localSecondary = 0;
        // A tile of an even background alone (much of a frame's edges) needs no ray directions.
        bool anyHit = !flatBackground;
        for (int y = y0; y < y1 && !anyHit; ++y) anyHit = anyFinite(&img.depth[img.index(x0, y)], x1 - x0);
        if (anyHit) {
            shadeTile(x0, y0, x1, y1, localIters, localSecondary);
        } else {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) writeMiss(x, y, ctx.scene.shading.background.top);
        }
        if (refining && adaptive) {
            const auto [ix0, iy0, ix1, iy1] = interior(x0, y0, x1, y1);
            if (ix0 < ix1 && iy0 < iy1) markRefinement(img, cam, ix0, iy0, ix1, iy1, refine.data());
        }
        shadeIters += localIters;
        secondary += localSecondary;
    }, SHADE_TILE);
    // More samples where the centres disagree with their neighbours (or everywhere).
    uint64_t refinedCount = 0, blurIters = 0;
    std::atomic<uint64_t> traced{0};
    if (refining) {
        std::atomic<uint64_t> marked{0};
        // The same tiles as the shading pass (forTiles splits alike every time): their rings.
        forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
            uint64_t local = 0;
            if (adaptive) {
                auto [ix0, iy0, ix1, iy1] = interior(x0, y0, x1, y1);
                if (ix0 >= ix1 || iy0 >= iy1) ix0 = ix1 = x0, iy0 = iy1 = y0;  // no interior: all ring
                if (y0 < iy0) markRefinement(img, cam, x0, y0, x1, iy0, refine.data());  // top rows
                if (iy1 < y1) markRefinement(img, cam, x0, iy1, x1, y1, refine.data());  // bottom rows
                if (iy0 < iy1) {
                    if (x0 < ix0) markRefinement(img, cam, x0, iy0, ix0, iy1, refine.data());  // left
                    if (ix1 < x1) markRefinement(img, cam, ix1, iy0, x1, iy1, refine.data());  // right
                }
            }
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    uint8_t& r = refine[img.index(x, y)];
                    if (!adaptive) r = uint8_t(Refine::Edge);
                    local += Refine(r) != Refine::None;
                }
            marked += local;
        }, SHADE_TILE);
        refinedCount = marked;
        // Motion blur and depth of field: the pixels whose samples spread over the shutter and
        // the lens take the blur slots' scenes and cameras (render/blur.h).
        BlurFrame blur;
        if ((scene.camera.shutter > 0 && opt.sceneAt) || scene.camera.aperture > 0)
            blur = makeBlurFrame(scene, cam, opt.sceneAt, img);
        thread_local std::vector<uint8_t> blurMarks;
        if (blur.active()) {
            thread_local Image d0, d1;  // the depth passes at the first and the last slot time
            Camera c0 = cam, c1 = cam;
            if (blur.motion) {
                const Scene& s0 = blur.views.front()->scene;
                const Scene& s1 = blur.views.back()->scene;
                c0 = makeCamera(s0.camera, cam.width, cam.height);
                c1 = makeCamera(s1.camera, cam.width, cam.height);
                blurIters += traceDepth(d0, s0, c0, opt).iterations;
                blurIters += traceDepth(d1, s1, c1, opt).iterations;
            }
            markBlur(blur, cam, img, blur.motion ? &d0 : nullptr, c0, blur.motion ? &d1 : nullptr, c1, refine,
                     blurMarks);
            uint64_t count = 0;
            for (size_t i = 0; i < blurMarks.size(); ++i) {
                if (!adaptive) blurMarks[i] = uint8_t(Refine::Edge);
                refine[i] = std::max(refine[i], blurMarks[i]);
                count += refine[i] != uint8_t(Refine::None);
            }
            refinedCount = count;
        }
        const Refiner refiner(scene, cam, ctx, img, refine, passes, &blur, blur.active() ? blurMarks.data() : nullptr);
        forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
            uint64_t n = 0, sec = 0;
            shadeIters += refiner.tile(x0, y0, x1, y1, n, sec);
            traced += n;
            secondary += sec;
        }, REFINE_TILE);
    }
    if (passes && opt.sceneAt) writeMotionVectors(img, scene, cam, opt.sceneAt, NP_CHANNELS + passCount);
    if (stats) {
        *stats = makeStats(cam, pass, opt, shadeIters.load() + blurIters, marchSeconds, secondsSince(start));
        stats->samples = stats->rays + traced.load();
        stats->refined = refinedCount;
        stats->secondary = secondary.load();
    }
}

std::string statsJson(const RenderStats& s, const Scene& scene) {
    return fmt::format(
        "{{\n  \"width\": {},\n  \"height\": {},\n  \"rays\": {},\n  \"hits\": {},\n  \"iterations\": {},\n"
        "  \"march_iterations\": {},\n  \"iterations_per_pixel\": {:.3f},\n  \"seconds\": {:.6f},\n"
        "  \"march_seconds\": {:.6f},\n  \"samples\": {},\n  \"refined_fraction\": {:.6f},\n"
        "  \"samples_per_pixel\": {:.3f},\n  \"secondary_rays\": {},\n"
        "  \"method\": \"{}\",\n  \"algebra\": \"{}\",\n  \"z_resolution\": {},\n  \"threads\": {}\n}}\n",
        s.width, s.height, s.rays, s.hits, s.iterations, s.marchIterations,
        s.rays ? double(s.iterations) / double(s.rays) : 0.0, s.seconds, s.marchSeconds, s.samples,
        s.rays ? double(s.refined) / double(s.rays) : 0.0, s.rays ? double(s.samples) / double(s.rays) : 0.0,
        s.secondary, toString(scene.march.method), toString(scene.fractal.algebra), scene.march.zResolution, s.threads);
}

}  // namespace j4d
