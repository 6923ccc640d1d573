#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "core/error.h"
#include "render/march.h"
#include "render/march_simd.h"
#include "render/shading.h"
#include "render/tiles.h"

namespace j4d {

namespace {

struct DepthPass {
    Image& img;
    uint64_t iterations = 0;
    uint64_t hits = 0;
};

/// Depth of every pixel. fixed, poststep and hybrid go through the packet marcher (float,
/// SIMD); de through the scalar reference (double).
DepthPass traceDepth(Image& out, const Scene& scene, const Camera& cam, const RenderOptions& opt) {
    // Every pixel's depth is written by its tile (in parallel), so nothing is cleared here.
    out.resize(scene.image.width, scene.image.height);
    DepthPass pass{out};
    MarchSetup setup = makeMarchSetup(scene);
    const bool packets = scene.march.method != Method::DE;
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
    pm.skipByDE = scene.march.method == Method::Hybrid;
    pm.safety = float(scene.march.deSafety);

    std::atomic<uint64_t> iters{0}, hits{0};
    forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
        uint64_t localIters = 0, localHits = 0;
        for (int y = y0; y < y1; ++y)
            std::fill_n(&pass.img.depth[pass.img.index(x0, y)], x1 - x0, std::numeric_limits<float>::infinity());
        if (!packets) {
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    RayHit h = marchRay(setup, cam.eye, cam.ray(x, y));
                    localIters += h.iterations;
                    if (h.hit) {
                        ++localHits;
                        pass.img.depth[pass.img.index(x, y)] = float(h.t);
                    }
                }
        } else {
            // Rays that can meet the set, in 4x4 blocks so neighbouring lanes stay coherent.
            constexpr int MAXRAYS = TILE * TILE, MAXBLOCKS = MAXRAYS / 16;
            alignas(64) float dx[MAXRAYS], dy[MAXRAYS], dz[MAXRAYS], dw[MAXRAYS], t0[MAXRAYS], t1[MAXRAYS], th[MAXRAYS],
                ts[MAXRAYS];
            alignas(64) float cx[MAXBLOCKS], cy[MAXBLOCKS], cz[MAXBLOCKS], cw[MAXBLOCKS], spread[MAXBLOCKS],
                c0[MAXBLOCKS], c1[MAXBLOCKS], cOut[MAXBLOCKS];
            int px[MAXRAYS], py[MAXRAYS], blockOf[MAXRAYS];
            size_t n = 0, blocks = 0;
            for (int by = y0; by < y1; by += 4)
                for (int bx = x0; bx < x1; bx += 4) {
                    int ex = std::min(bx + 4, x1), ey = std::min(by + 4, y1);
                    // The cone around this block: axis through its centre, spread to its widest ray.
                    Vec4 axis = glm::normalize(cam.toWorld(cam.screen(0.5 * (bx + ex - 1), 0.5 * (by + ey - 1))));
                    double widest = 0, lo = INFINITY, hi = 0;
                    size_t first = n;
                    for (int y = by; y < ey; ++y)
                        for (int x = bx; x < ex; ++x) {
                            Vec4 d = cam.ray(x, y);
                            double a, b;
                            if (!rayInterval(setup, cam.eye, d, a, b)) continue;
                            dx[n] = float(d.x), dy[n] = float(d.y), dz[n] = float(d.z), dw[n] = float(d.w);
                            t0[n] = float(a), t1[n] = float(b);
                            px[n] = x, py[n] = y, blockOf[n] = int(blocks);
                            widest = std::max(widest, 2.0 - 2.0 * glm::dot(d, axis));  // |d - axis|^2
                            lo = std::min(lo, a), hi = std::max(hi, b);
                            ++n;
                        }
                    if (n == first) continue;
                    cx[blocks] = float(axis.x), cy[blocks] = float(axis.y), cz[blocks] = float(axis.z),
                    cw[blocks] = float(axis.w);
                    spread[blocks] = float(std::sqrt(std::max(widest, 0.0)) * (1 + 1e-6));
                    c0[blocks] = float(lo), c1[blocks] = float(hi);
                    ++blocks;
                }
            const float* tStart = nullptr;
            if (pm.skipByDE && blocks) {
                localIters += coneStart(pm, blocks, cx, cy, cz, cw, spread, c0, c1, cOut);
                for (size_t i = 0; i < n; ++i) ts[i] = cOut[blockOf[i]];
                tStart = ts;
            }
            localIters += marchPacket(pm, n, dx, dy, dz, dw, t0, t1, tStart, th);
            for (size_t i = 0; i < n; ++i)
                if (std::isfinite(th[i])) {
                    ++localHits;
                    pass.img.depth[pass.img.index(px[i], py[i])] = th[i];
                }
        }
        iters += localIters;
        hits += localHits;
    });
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

void renderInto(Image& out, const Scene& scene, const RenderOptions& opt, RenderStats* stats) {
    auto start = std::chrono::steady_clock::now();
    Camera cam = makeCamera(scene.camera, scene.image.width, scene.image.height);
    DepthPass pass = traceDepth(out, scene, cam, opt);
    double marchSeconds = secondsSince(start);
    Image& img = pass.img;
    const ShadingContext ctx(scene, cam);
    const Normals normals = scene.shading.normals;
    std::atomic<uint64_t> shadeIters{0};
    forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
        uint64_t localIters = 0;
        const TileRays rays(cam, x0, y0, x1, y1);
        // The tile's hits are shaded together (shadow rays and AO taps in SIMD packets).
        std::vector<ShadeInput> inputs;
        std::vector<float*> targets;
        inputs.reserve(size_t(x1 - x0) * size_t(y1 - y0));
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                float* px = img.pixel(x, y);
                double t = img.depth[img.index(x, y)];
                Vec4 dir = cam.toWorld(rays(x, y));
                if (!std::isfinite(t)) {
                    Vec3 bg = missColor(ctx, dir);
                    px[0] = float(bg.r), px[1] = float(bg.g), px[2] = float(bg.b);
                    px[3] = 0.0f;
                    continue;
                }
                ShadeInput in;
                in.point = cam.eye + t * dir;
                in.dir = dir;
                in.t = t;
                in.footprint = t * 2.0 * cam.tanHalfFov / cam.height;
                if (normals == Normals::Gradient) {
                    double h = 0.5 * in.footprint;
                    in.normal = gradientNormal(scene.fractal, cam, in.point, dir, h, localIters);
                } else {
                    in.normal = cam.toWorld(depthNormal(img, cam, rays, x, y, normals));
                }
                inputs.push_back(in);
                targets.push_back(px);
            }
        std::vector<ShadeResult> results(inputs.size());
        shadeHits(ctx, inputs.data(), inputs.size(), results.data());
        for (size_t i = 0; i < results.size(); ++i) {
            const ShadeResult& r = results[i];
            float* px = targets[i];
            localIters += r.iterations;
            px[0] = float(r.color.r), px[1] = float(r.color.g), px[2] = float(r.color.b), px[3] = 1.0f;
        }
        shadeIters += localIters;
    });
    if (stats) *stats = makeStats(cam, pass, opt, shadeIters.load(), marchSeconds, secondsSince(start));
}

std::string statsJson(const RenderStats& s, const Scene& scene) {
    return fmt::format(
        "{{\n  \"width\": {},\n  \"height\": {},\n  \"rays\": {},\n  \"hits\": {},\n  \"iterations\": {},\n"
        "  \"march_iterations\": {},\n  \"iterations_per_pixel\": {:.3f},\n  \"seconds\": {:.6f},\n"
        "  \"march_seconds\": {:.6f},\n"
        "  \"method\": \"{}\",\n  \"algebra\": \"{}\",\n  \"z_resolution\": {},\n  \"threads\": {}\n}}\n",
        s.width, s.height, s.rays, s.hits, s.iterations, s.marchIterations,
        s.rays ? double(s.iterations) / double(s.rays) : 0.0, s.seconds, s.marchSeconds, toString(scene.march.method),
        toString(scene.fractal.algebra), scene.march.zResolution, s.threads);
}

}  // namespace j4d
