#include "render/depth_pass.h"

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
#include "core/huge_pages.h"
#include "render/blur.h"
#include "render/cone_simd.h"
#include "render/lens.h"
#include "render/march.h"
#include "render/march_simd.h"
#include "render/pack_simd.h"
#include "render/precision.h"
#include "render/sampling.h"
#include "render/shading.h"
#include "render/tiles.h"

namespace j4d {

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
    const DetailLevel d = frameDetail(scene, cam.eye, 2.0 * cam.tanHalfFov / cam.height);
    if (d.on) {
        pm.detail = true;
        pm.maxIterations = d.certIterations;
        pm.detailN = float(d.n), pm.detailLn = float(d.ln), pm.detailS = float(d.s), pm.detailLo = float(d.lo);
        pm.detailHi = float(d.hi), pm.detailLb = float(d.lb), pm.detailLmax = float(d.lmax);
        pm.levelIterations = d.levelIterations;
        pm.zResolution = d.samples;
        pm.detailTMin = float(d.tMin);
    }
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
    uint64_t iters = marchPacket(pm, RayBatch{owner.size(), x.data(), y.data(), z.data(), w.data(), a.data(), b.data(), nullptr,
                                 t.data(), c.data()});
    for (size_t k = 0; k < owner.size(); ++k) {
        if (!std::isfinite(t[k])) continue;
        const size_t i = owner[k];
        tHit[i] = t[k], cut[i] = c[k], clipBy[i] = second[i].code;
    }
    return iters;
}

/// The cone spread (march_simd.h: coneStart) that covers rays leaning out by at most sqrt(widest).
float coneSpread(double widest) {
    return float(std::sqrt(std::max(widest, 0.0)) * (1 + 1e-6));
}

namespace {

/// The depth pass's tiles: 256 cone blocks and 4096 rays a call keep the cone chains' and the
/// packet marcher's lanes and packets in flight busy (smaller tiles left lanes idle:
/// docs/render-tuning.md).
constexpr int DEPTH_TILE = 64;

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
                   Image& img, ByteBuffer& codes, uint64_t& hits) {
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
            iterations += coneStart(pm, ConeBatch{blocks, cx, cy, cz, cw, spread, c0, c1, cOut});
            for (size_t b = 0; b < blocks; ++b) std::fill(ts + blockStart[b], ts + blockStart[b + 1], cOut[b]);
            tStart = ts;
        }
        iterations += marchPacket(pm, RayBatch{n, dx, dy, dz, dw, t0, t1, tStart, th, cut});
        if (anySecond) iterations += marchSecondSpans(pm, n, dx, dy, dz, dw, second, has2, th, cut, clipBy);
        for (size_t i = 0; i < n; ++i)
            if (std::isfinite(th[i])) {
                ++hits;
                img.depth[img.index(px[i], py[i])] = th[i];
                codes[img.index(px[i], py[i])] = cut[i] ? clipBy[i] : CUT_NONE;
            }
        return iterations;
    }
};

}  // namespace

/// Depth of every pixel. fixed, poststep and hybrid go through the packet marcher (float,
/// SIMD); de through the scalar reference (double).
DepthPass traceDepth(Image& out, ByteBuffer& cut, const Scene& scene, const Camera& cam,
                     const RenderOptions& opt) {
    // Every pixel's depth is written by its tile (in parallel), so nothing is cleared here.
    out.resize(scene.image.width, scene.image.height);
    cut.resize(size_t(scene.image.width) * scene.image.height);
    DepthPass pass{out, cut};
    MarchSetup setup = makeMarchSetup(scene);
    const bool packets = usePackets(scene);
    const PacketMarch pm = makePacketMarch(scene, cam);
    const HitPrecision precision = hitPrecision(scene, cam, setup);

    std::atomic<uint64_t> iters{0}, hits{0};
    forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
        uint64_t localIters = 0, localHits = 0;
        for (int y = y0; y < y1; ++y) {
            std::fill_n(&pass.img.depth[pass.img.index(x0, y)], x1 - x0, std::numeric_limits<float>::infinity());
            std::fill_n(&pass.cut[pass.img.index(x0, y)], x1 - x0, 0);
        }
        if (!packets) {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    RayHit h = marchRay(setup, cam.eye, cam.ray(x, y));
                    localIters += h.iterations;
                    h = closeUpHit(precision, setup, cam.eye, cam.ray(x, y), h.t, h.cut, localIters);
                    if (h.hit) {
                        ++localHits;
                        pass.img.depth[pass.img.index(x, y)] = float(h.t);
                        pass.cut[pass.img.index(x, y)] = h.cut;  // the code: near clip or plane
                    }
                }
        } else {
            DepthTileScratch& kept = threadScratch<DepthTileScratch>();  // some 530 KB: off the stack
            localIters += kept.march(cam, setup, pm, x0, y0, x1, y1, pass.img, pass.cut, localHits);
            // Close-ups: the hits whose pixel the float packets do not resolve, again in double.
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    const size_t i = pass.img.index(x, y);
                    if (!precision.remarch(pass.img.depth[i])) continue;
                    const RayHit h =
                        closeUpHit(precision, setup, cam.eye, cam.ray(x, y), pass.img.depth[i], pass.cut[i], localIters);
                    if (!h.hit) --localHits;
                    pass.img.depth[i] = h.hit ? float(h.t) : std::numeric_limits<float>::infinity();
                    pass.cut[i] = h.hit ? h.cut : CUT_NONE;
                }
        }
        iters += localIters;
        hits += localHits;
    }, DEPTH_TILE);
    pass.iterations = iters;
    pass.hits = hits;
    return pass;
}

}  // namespace j4d
