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
#include "fractal/palette_fit.h"
#include "render/blur.h"
#include "render/cascade.h"
#include "render/depth_pass.h"
#include "render/lens.h"
#include "render/lens_grain.h"
#include "render/march.h"
#include "render/march_simd.h"
#include "render/pack_simd.h"
#include "render/pixel_passes.h"
#include "render/refiner.h"
#include "render/render_stats.h"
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

}  // namespace

Image renderDepth(const Scene& scene, const RenderOptions& opt, RenderStats* stats, ByteBuffer* cuts) {
    auto start = std::chrono::steady_clock::now();
    Camera cam = makeCamera(scene.camera, scene.image.width, scene.image.height);
    Image img;
    ByteBuffer own;
    DepthPass pass = traceDepth(img, cuts ? *cuts : own, scene, cam, opt);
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

/// A shading tile marks the pixels whose whole neighbourhood it holds, while its colours are in
/// cache; the one-pixel ring along its inner edges waits until every tile is shaded.
std::array<int, 4> interior(const Camera& cam, int x0, int y0, int x1, int y1) {
    return std::array<int, 4>{x0 ? x0 + 1 : 0, y0 ? y0 + 1 : 0, x1 < cam.width ? x1 - 1 : x1,
                              y1 < cam.height ? y1 - 1 : y1};
}

/// The centre samples of a frame, shaded a tile at a time: what renderInto's shading pass holds.
struct CentreShading {
    Image& img;
    const ByteBuffer& cutCodes;  // the depth pass's (DepthPass::cut)
    const Scene& scene;
    const Camera& cam;
    const ShadingContext& ctx;
    const Normals normals;
    const CutSet cuts;
    const bool passes;
    const size_t passCount;
    const bool flatBackground;
    const bool latticeShadows;  // the shadow lattice (render/shadow_lattice.h); off: every centre traces

    /// A pixel whose centre ray missed: the background, transparent, and no passes.
    void writeMiss(int x, int y, float r, float g, float b) const {
        float* px = img.pixel(x, y);
        px[0] = r, px[1] = g, px[2] = b;
        px[3] = 0.0f;
        if (passes) std::fill_n(img.auxPixel(x, y), NP_CHANNELS + passCount, 0.0f);
    }

    /// The centre samples of a tile: the depth contract's rays, shaded.
    void shadeTile(int x0, int y0, int x1, int y1, uint64_t& localIters, uint64_t& localSecondary) const {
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
            // The row's misses: their camera-space directions' up and forward components, for
            // the background in float lanes (missColors) once the row is through.
            int missX[SHADE_TILE], misses = 0;
            float up[SHADE_TILE], forward[SHADE_TILE];
            for (int x = x0; x < x1; ++x) {
                double t = img.depth[img.index(x, y)];
                if (!std::isfinite(t)) {
                    const Vec3& ray = rays(x, y);
                    missX[misses] = x, up[misses] = float(ray.y), forward[misses++] = float(ray.z);
                    continue;
                }
                Vec4 dir = cam.toWorld(rays(x, y));
                ShadeInput in;
                in.point = cam.eye + t * dir;
                in.dir = dir;
                in.t = t;
                const uint8_t cut = cutCodes[img.index(x, y)];
                in.cut = cut;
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
            if (misses) {
                float r[SHADE_TILE], g[SHADE_TILE], b[SHADE_TILE];
                missColors(ctx, size_t(misses), up, forward, r, g, b);
                for (int k = 0; k < misses; ++k) writeMiss(missX[k], y, r[k], g[k], b[k]);
            }
        }
        results.resize(inputs.size());
        thread_local std::vector<ShadowNeighbours> lattice;
        lattice.resize(inputs.size());
        if (latticeShadows) shadowLattice(where.data(), where.size(), x0, y0, x1, y1, lattice.data());
        shadeAtLevels(ctx, cam, inputs.data(), inputs.size(), needNormal.data(), normals == Normals::Gradient,
                      results.data(), localIters, latticeShadows ? lattice.data() : nullptr);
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
    }

    /// One tile of the shading pass: shaded, or the background alone.
    void tile(int x0, int y0, int x1, int y1, uint64_t& localIters, uint64_t& localSecondary) const {
        // A tile of an even background alone (much of a frame's edges) needs no ray directions.
        bool anyHit = !flatBackground;
        for (int y = y0; y < y1 && !anyHit; ++y) anyHit = anyFinite(&img.depth[img.index(x0, y)], x1 - x0);
        if (anyHit) {
            shadeTile(x0, y0, x1, y1, localIters, localSecondary);
        } else {  // every miss has the one colour missColors gives whatever the direction
            const float any = 0;
            float r, g, b;
            missColors(ctx, 1, &any, &any, &r, &g, &b);
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) writeMiss(x, y, r, g, b);
        }
    }
};

/// The refinement marks of one shading tile's ring (its interior was marked as it was shaded),
/// or, without adaptive sampling, every pixel of it; returns how many of its pixels are marked.
uint64_t markRing(Image& img, const Camera& cam, bool adaptive, ByteBuffer& refine, int x0, int y0, int x1,
                  int y1) {
    uint64_t local = 0;
    if (adaptive) {
        auto [ix0, iy0, ix1, iy1] = interior(cam, x0, y0, x1, y1);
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
    return local;
}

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
    // The cut codes of the centres, kept per calling thread as `refine` below is.
    static thread_local ByteBuffer keptCut;
    DepthPass pass = traceDepth(out, keptCut, scene, cam, opt);
    double marchSeconds = secondsSince(start);
    Image& img = pass.img;
    // The light fill's fit (fractal/light_fit.h) runs here, on the render's threads, and so does
    // the set's palette fit where a hit will need it: the first tile to colour a hit computed it
    // while the other tiles' threads waited for it (a process's first frame; later frames find it
    // kept). The fit is the same bits on any number of threads.
    std::optional<ShadingContext> context;
    onThreads(opt.threads, [&] {
        if (pass.hits) scenePaletteFit(scene);
        context.emplace(scene, cam, nearestDepth(img.depth));
    });
    const ShadingContext& ctx = *context;
    const Normals normals = scene.shading.normals;
    const CutSet cuts = makeCutSet(scene.cut);
    const bool passes = opt.passes;
    const size_t passCount = shadePassChannels().size();
    const bool flatBackground = evenBackground(scene.shading);
    std::atomic<uint64_t> shadeIters{0}, secondary{0};
    // Refinement marks (more samples where the centres disagree with their neighbours). Kept per
    // calling thread (frame loops render one frame after another); the tiles run on other
    // threads, so they must see it through this reference, not by its name.
    static thread_local ByteBuffer kept;
    ByteBuffer& refine = kept;
    const bool refining = scene.image.samples > 1, adaptive = scene.image.adaptive == Toggle::On;
    if (refining) refine.resize(size_t(cam.width) * cam.height);
    const CentreShading shading{img, pass.cut, scene, cam, ctx, normals, cuts, passes, passCount, flatBackground,
                                !opt.fullRateShadows};
    forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
        uint64_t localIters = 0, localSecondary = 0;
        shading.tile(x0, y0, x1, y1, localIters, localSecondary);
        if (refining && adaptive) {
            const auto [ix0, iy0, ix1, iy1] = interior(cam, x0, y0, x1, y1);
            if (ix0 < ix1 && iy0 < iy1) markRefinement(img, cam, ix0, iy0, ix1, iy1, refine.data());
        }
        shadeIters += localIters;
        secondary += localSecondary;
    }, SHADE_TILE);
    if (refining && opt.onCentre) opt.onCentre(img);
    // More samples where the centres disagree with their neighbours (or everywhere).
    uint64_t refinedCount = 0, blurIters = 0;
    std::atomic<uint64_t> traced{0};
    if (refining) {
        std::atomic<uint64_t> marked{0};
        // The same tiles as the shading pass (forTiles splits alike every time): their rings.
        forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
            marked += markRing(img, cam, adaptive, refine, x0, y0, x1, y1);
        }, SHADE_TILE);
        refinedCount = marked;
        // Motion blur and depth of field: the pixels whose samples spread over the shutter and
        // the lens take the blur slots' scenes and cameras (render/blur.h).
        BlurFrame blur;
        if ((scene.camera.shutter > 0 && opt.sceneAt) || scene.camera.aperture > 0)
            onThreads(opt.threads, [&] { blur = makeBlurFrame(scene, cam, opt.sceneAt, img); });
        thread_local std::vector<uint8_t> blurMarks;
        // The gathered pixels (a blurred pixel's mean of the centre image), where no cascade goes.
        thread_local ByteBuffer gatheredKept;
        gatheredKept.clear();
        // Through a lens alone, the out-of-focus pixels' grain (render/lens_grain.h): their circles
        // (markBlur's) and their samples' spread.
        const bool grain = blur.lens && !blur.motion && adaptive;
        thread_local FloatBuffer circles;  // every pixel written (markBlur)
        thread_local std::vector<float> spread;
        if (blur.active()) {
            thread_local Image d0, d1;  // the depth passes at the first and the last slot time
            thread_local ByteBuffer cut0, cut1;
            Camera c0 = cam, c1 = cam;
            if (blur.motion) {
                const Scene& s0 = blur.views.front()->scene;
                const Scene& s1 = blur.views.back()->scene;
                c0 = makeCamera(s0.camera, cam.width, cam.height);
                c1 = makeCamera(s1.camera, cam.width, cam.height);
                blurIters += traceDepth(d0, cut0, s0, c0, opt).iterations;
                blurIters += traceDepth(d1, cut1, s1, c1, opt).iterations;
            }
            thread_local FloatBuffer gathered;  // written, and read, only at the gathered pixels
            markBlur(blur, cam, img, blur.motion ? &d0 : nullptr, c0, blur.motion ? &d1 : nullptr, c1, refine,
                     blurMarks, gathered, opt.threads, opt.cancel, grain ? &circles : nullptr);
            std::atomic<uint64_t> count{0};
            gatheredKept.resize(blurMarks.size());  // every pixel written below
            const size_t gatheredPassCount = size_t(gatheredPasses(img)), stride = 3 + gatheredPassCount;
            // Per pixel, so on the render's threads (the same bits in any split); the tiles see
            // the thread_local buffers through these references, not by their names.
            std::vector<uint8_t>& marks = blurMarks;
            ByteBuffer& gatheredAt = gatheredKept;
            const FloatBuffer& means = gathered;
            forTiles(cam.width, cam.height, opt.threads, opt.cancel, [&](int x0, int y0, int x1, int y1) {
                uint64_t local = 0;
                for (int y = y0; y < y1; ++y)
                    for (size_t i = img.index(x0, y), end = img.index(x1 - 1, y) + 1; i < end; ++i) {
                        if (!adaptive) marks[i] = uint8_t(Refine::Edge);
                        // A pixel moving over an even stretch of the centre image: that stretch's mean,
                        // its shading passes too (so that they still add up to its colour).
                        gatheredAt[i] = marks[i] == BLUR_GATHERED;
                        if (gatheredAt[i]) {
                            std::copy_n(&means[i * stride], 3, &img.rgba[i * 4]);
                            std::copy_n(&means[i * stride + 3], gatheredPassCount, shadePassesOf(img, i));
                            marks[i] = uint8_t(Refine::None);
                        }
                        // An edge of the frame's own (the antialiasing's) is no guard band's.
                        if (refine[i] == uint8_t(Refine::Edge)) marks[i] = blurLevel(marks[i]);
                        refine[i] = std::max(refine[i], blurLevel(marks[i]));
                        local += refine[i] != uint8_t(Refine::None);
                    }
                count += local;
            }, SHADE_TILE);
            refinedCount = count;
        }
        if (grain) spread.resize(img.depth.size());  // written where a pixel takes lens samples
        // The refinement's cascade (render/cascade.h): adaptive frames only (the others refine all).
        const bool cascade = adaptive;
        std::vector<MovedPixel> moved;
        RefineCounts r = refinePixels(scene, cam, ctx, img, refine, passes, &blur,
                                      blur.active() ? blurMarks.data() : nullptr, opt,
                                      grain ? spread.data() : nullptr, cascade ? &moved : nullptr, CASCADE_CONTRAST);
        if (cascade) {
            uint64_t cascaded = 0;
            const RefineCounts c = refineCascade(scene, cam, ctx, img, refine,
                                                 gatheredKept.empty() ? nullptr : gatheredKept.data(),
                                                 std::move(moved), passes, opt, cascaded);
            r += c;
            refinedCount += cascaded;
        }
        if (grain) shrinkLensGrain(img, circles, spread, refine.data(), blurMarks.data(), opt.threads, opt.cancel);
        shadeIters += r.iterations;
        traced += r.traced;
        secondary += r.secondary;
    }
    if (passes && opt.sceneAt) writeMotionVectors(img, scene, cam, opt.sceneAt, NP_CHANNELS + passCount);
    if (stats) {
        *stats = makeStats(cam, pass, opt, shadeIters.load() + blurIters, marchSeconds, secondsSince(start));
        stats->samples = stats->rays + traced.load();
        stats->refined = refinedCount;
        stats->secondary = secondary.load();
    }
}

}  // namespace j4d
