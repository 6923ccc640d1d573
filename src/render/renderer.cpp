#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "render/march.h"
#include "render/march_simd.h"

namespace j4d {

namespace {

// Under ThreadSanitizer: oneTBB's libtbb.so is not instrumented, so TSan cannot see that a tile
// task starts after parallel_for is called and ends before it returns, and it reports every
// read of the caller's captured state. forTiles says so at the fork and at the join, through two
// addresses, so that tiles are never ordered against each other: races between tiles stay visible.
#if defined(__SANITIZE_THREAD__)
#define J4D_TSAN_FORK_JOIN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define J4D_TSAN_FORK_JOIN 1
#endif
#endif
#ifdef J4D_TSAN_FORK_JOIN
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

constexpr int TILE = 16;  // pixels per tile side: small enough to balance, big enough to amortise

/// Runs fn(x0, y0, x1, y1) over tiles of at most TILE x TILE pixels on `threads` threads
/// (0 = all cores).
template <class Fn>
void forTiles(int width, int height, int threads, const std::atomic<bool>* cancel, Fn&& fn) {
    // More threads than TBB's workers (the cores) cannot run anyway; asking only earns a warning.
    int cores = tbb::this_task_arena::max_concurrency();
    int n = threads > 0 ? std::min(threads, cores) : cores;
    tbb::task_arena arena(n);
#ifdef J4D_TSAN_FORK_JOIN
    char fork = 0, join = 0;
    __tsan_release(&fork);
#endif
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range2d<int>(0, height, TILE, 0, width, TILE),
            [&](const tbb::blocked_range2d<int>& r) {
#ifdef J4D_TSAN_FORK_JOIN
                __tsan_acquire(&fork);
#endif
                if (!(cancel && cancel->load(std::memory_order_relaxed)))
                    fn(r.cols().begin(), r.rows().begin(), r.cols().end(), r.rows().end());
#ifdef J4D_TSAN_FORK_JOIN
                __tsan_release(&join);
#endif
            },
            tbb::simple_partitioner());  // chunks never exceed TILE x TILE
    });
#ifdef J4D_TSAN_FORK_JOIN
    __tsan_acquire(&join);
#endif
    if (cancel && cancel->load()) throw Interrupted();
}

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

/// Unit camera-space ray directions of one tile and a one-pixel border around it, computed
/// once: the normals look at each pixel's neighbours, which would otherwise normalise every
/// direction five times.
struct TileRays {
    static constexpr int SIDE = TILE + 2;
    int x0 = 0, y0 = 0;
    Vec3 unit[SIDE * SIDE];

    TileRays(const Camera& cam, int tx0, int ty0, int tx1, int ty1) : x0(tx0 - 1), y0(ty0 - 1) {
        for (int y = y0; y <= ty1; ++y)
            for (int x = x0; x <= tx1; ++x) unit[(y - y0) * SIDE + (x - x0)] = glm::normalize(cam.screen(x, y));
    }
    const Vec3& operator()(int x, int y) const { return unit[(y - y0) * SIDE + (x - x0)]; }
    /// Camera-space hit point of pixel (x, y) from its depth (t along the unit ray).
    Vec3 hitPoint(int x, int y, double t) const { return t * (*this)(x, y); }
};

/// Normal from the depth buffer, in camera space (right, up, forward), facing the camera.
/// This is eqs. 7-9 done in camera space: the tangents are differences of neighbouring hit
/// points, so perspective and the pixel spacing (the paper's epsilon) are exact. A neighbour
/// that missed, or lies on another shelf (depth jump beyond MAX_SLOPE pixel footprints), is
/// replaced by the one on the other side, or by a flat step.
Vec3 depthNormal(const Image& img, const Camera& cam, const TileRays& rays, int x, int y, Normals mode) {
    constexpr double MAX_SLOPE = 12.0;
    double t = img.depth[img.index(x, y)];
    Vec3 p = rays.hitPoint(x, y, t);
    double footprint = t * 2.0 * cam.tanHalfFov / cam.height;
    auto at = [&](int dx, int dy, Vec3& q) {
        int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= img.width || ny >= img.height) return false;
        double tn = img.depth[img.index(nx, ny)];
        if (!std::isfinite(tn) || std::abs(tn - t) > MAX_SLOPE * footprint * std::max(std::abs(dx), std::abs(dy)))
            return false;
        q = rays.hitPoint(nx, ny, tn);
        return true;
    };
    // Tangent along +dx (dy = 0) or +up (dx = 0, image rows grow downward).
    auto tangent = [&](int dx, int dy, bool twoSided) {
        Vec3 a(0), b(0);
        bool hasA = at(dx, dy, a), hasB = twoSided && at(-dx, -dy, b);
        if (hasA && hasB) return (a - b) * 0.5;
        if (hasA) return a - p;
        if (hasB) return p - b;
        // Flat: the step a neighbour on the same depth would give.
        return rays.hitPoint(x + dx, y + dy, t) - p;
    };
    Vec3 tx, ty;
    switch (mode) {
        case Normals::ZBuffer2:  // right and below only (Hart et al.)
            tx = tangent(1, 0, false);
            ty = -tangent(0, 1, false);
            break;
        case Normals::ZBuffer8: {  // the four diagonals join the two axes, weighted 1:2 (Sobel)
            tx = 2.0 * tangent(1, 0, true);
            ty = -2.0 * tangent(0, 1, true);
            Vec3 a(0), b(0);
            for (int s : {-1, 1}) {
                tx += at(1, s, a) && at(-1, s, b) ? (a - b) * 0.5 : tangent(1, 0, true);
                ty += at(s, -1, a) && at(s, 1, b) ? (a - b) * 0.5 : -tangent(0, 1, true);
            }
            break;
        }
        default:  // ZBuffer4, eqs. 7-9
            tx = tangent(1, 0, true);
            ty = -tangent(0, 1, true);
            break;
    }
    Vec3 n = glm::cross(tx, ty);  // right x up = toward the camera (-forward)
    double len = glm::length(n);
    if (!(len > 0)) return {0, 0, -1};
    n /= len;
    if (glm::dot(n, p) > 0) n = -n;
    return n;
}

/// Normal from the gradient of the field's potential, in world space, facing the ray's origin.
Vec4 gradientNormal(const FractalParams& f, const Camera& cam, const Vec4& p, const Vec4& dir, double h,
                    uint64_t& iters) {
    Vec4 axes[3] = {cam.right, cam.up, cam.forward};
    Vec4 g(0);
    for (const Vec4& a : axes) {
        double d = fieldPotential(f, p + h * a, &iters) - fieldPotential(f, p - h * a, &iters);
        g += d * a;
    }
    double len = glm::length(g);
    if (!(len > 0) || !std::isfinite(len)) return -dir;
    g /= len;
    if (glm::dot(g, dir) > 0) g = -g;
    return g;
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
    const ShadingParams& sh = scene.shading;
    const Vec4 light = glm::normalize(sh.light);
    std::atomic<uint64_t> shadeIters{0};
    forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
        uint64_t localIters = 0;
        const TileRays rays(cam, x0, y0, x1, y1);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                float* px = img.pixel(x, y);
                double t = img.depth[img.index(x, y)];
                if (!std::isfinite(t)) {
                    px[0] = float(sh.background.r), px[1] = float(sh.background.g), px[2] = float(sh.background.b);
                    px[3] = 0.0f;
                    continue;
                }
                Vec4 dir = cam.toWorld(rays(x, y));
                Vec4 n;
                if (sh.normals == Normals::Gradient) {
                    double h = 0.5 * t * 2.0 * cam.tanHalfFov / cam.height;
                    n = gradientNormal(scene.fractal, cam, cam.eye + t * dir, dir, h, localIters);
                } else {
                    n = cam.toWorld(depthNormal(img, cam, rays, x, y, sh.normals));
                }
                double diffuse = std::max(0.0, glm::dot(n, light));
                Vec4 reflected = 2.0 * glm::dot(n, light) * n - light;
                double spec = diffuse > 0 ? std::pow(std::max(0.0, glm::dot(reflected, -dir)), sh.shininess) : 0.0;
                Vec3 c = sh.color * (sh.ambient + (1.0 - sh.ambient) * diffuse) + Vec3(sh.specular * spec);
                px[0] = float(c.r), px[1] = float(c.g), px[2] = float(c.b), px[3] = 1.0f;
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
