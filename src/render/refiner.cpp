#include "render/refiner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <mutex>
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
#include "render/precision.h"
#include "render/march_simd.h"
#include "render/pack_simd.h"
#include "render/sampling.h"
#include "render/shading.h"
#include "render/tiles.h"
#include "render/depth_pass.h"
#include "render/pixel_passes.h"

namespace j4d {

namespace {

/// The refinement pass's tiles and batches: a few percent of the pixels are refined, so small
/// tiles would give the packets a handful of rays; 64x64 tiles and up to 4096 samples a batch
/// (256 pixels at 16 samples: most tiles' marked pixels in one batch, so each stage's march and
/// shading runs once a tile, docs/performance.md) fill them.
constexpr int REFINE_TILE = 64;
constexpr int REFINE_BATCH = 4096;
/// A blurred frame's batches are larger: their samples split over the blur slots' packets (one
/// per slot), which 1024 samples left a few rays each. Its cones stay those of CONE_BATCH
/// samples' groups (a cone around more rays is wider and starts them earlier), so a ray's march
/// and its iterations are those of a CONE_BATCH batch.
constexpr int BLUR_BATCH = 8192;
constexpr int CONE_BATCH = 4096;
/// The 8x8 squares of a refinement tile, and the cone groups a blurred batch holds.
constexpr int TILE_SQUARES = (REFINE_TILE / 8) * (REFINE_TILE / 8);
constexpr int CONE_GROUPS = BLUR_BATCH / CONE_BATCH;

/// The samples a motion-blurred detail pixel takes when its first two disagree with its centre:
/// half of image.samples (a multiple of 8), two in each quarter of the shutter. Not an edge, it
/// sees one surface move under it, whose colour along its path half the time strata follow
/// (docs/motion-blur.md: -8% of the orbit's iterations for 0.3 dB).
int motionDetail(int S) {
    return S >= 8 && S % 8 == 0 ? S / 2 : S;
}

/// The unit directions of pixel (x, y)'s n samples at offsets o (in components dx .. dw):
/// normalize(cam.toWorld(cam.screen(x + o.dx, y + o.dy))) with the same operations in the same
/// order (Camera::rowRays), so the same bits, in a loop the compiler vectorises.
J4D_VECTOR_CLONES
void sampleRays(const Camera& cam, int x, int y, const SampleOffset* __restrict o, int n, double* __restrict dx,
                double* __restrict dy, double* __restrict dz, double* __restrict dw) {
    // The camera's numbers in locals: the stores through dx .. dw cannot change them.
    const double rx = cam.right.x, ry = cam.right.y, rz = cam.right.z, rw = cam.right.w;
    const double ux = cam.up.x, uy = cam.up.y, uz = cam.up.z, uw = cam.up.w;
    const double fx = cam.forward.x, fy = cam.forward.y, fz = cam.forward.z, fw = cam.forward.w;
    const double xScale = cam.xScale, yScale = cam.yScale, aspectTan = cam.aspectTan, tanHalfFov = cam.tanHalfFov;
    const double px = x, py = y;
    for (int s = 0; s < n; ++s) {
        const double sx = (((px + o[s].dx) + 0.5) * xScale - 1.0) * aspectTan;
        const double sy = (1.0 - ((py + o[s].dy) + 0.5) * yScale) * tanHalfFov;
        const double vx = (sx * rx + sy * ux) + fx, vy = (sx * ry + sy * uy) + fy;
        const double vz = (sx * rz + sy * uz) + fz, vw = (sx * rw + sy * uw) + fw;
        const double inv = 1.0 / std::sqrt((vx * vx + vy * vy) + (vz * vz + vw * vw));
        dx[s] = vx * inv, dy[s] = vy * inv, dz[s] = vz * inv, dw[s] = vw * inv;
    }
}

/// glm::normalize of n directions in place (components in dx .. dw): v * (1 / sqrt((x^2 + y^2)
/// + (z^2 + w^2))), the same operations in the same order, so the same bits, in a loop the
/// compiler vectorises (the blur slots' sample rays: one dependent sqrt and division a sample).
J4D_VECTOR_CLONES
void normalizeRows(int n, double* __restrict dx, double* __restrict dy, double* __restrict dz, double* __restrict dw) {
    for (int i = 0; i < n; ++i) {
        const double vx = dx[i], vy = dy[i], vz = dz[i], vw = dw[i];
        const double inv = 1.0 / std::sqrt((vx * vx + vy * vy) + (vz * vz + vw * vw));
        dx[i] = vx * inv, dy[i] = vy * inv, dz[i] = vz * inv, dw[i] = vw * inv;
    }
}

/// The frame's (view 0) samples' stretches where rayIntervals is the sphere clip alone
/// (sphereClipOnly): per slot, whether it has one, [t0, t1] (code CUT_NEAR); computed with the
/// directions (rowIntervals) for both the cones and the packets.
struct KnownSpans {
    const double* t0;
    const double* t1;
    const uint8_t* ok;
};

/// Cones over the square groups of `side` pixels of a tile: each cone's axis goes through its
/// square's centre and its spread reaches the widest ray added to it; chained before the finer
/// cones inside (the refinement's per-pixel cones), they start those past the empty space they
/// share. (The depth pass tried them too and did not keep them: docs/render-tuning.md.)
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
    /// add() for rays of square k whose leans reach at most `lean` and whose stretches span [a, b]
    /// (max and min: the same numbers in any order).
    void merge(int k, double lean, double a, double b) {
        widest[k] = std::max(widest[k], lean);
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
        return coneStart(pm, ConeBatch{size_t(count), ax, ay, az, aw, spread, t0, t1, out});
    }
};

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
    const ByteBuffer& refine;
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
    /// A blurred frame whose views' marches differ only in their eyes: each batch's rays are
    /// marched in one packet run (traceViews).
    bool oneMarch = false;
    const uint8_t* blurred = nullptr;  // per pixel: markBlur's mark, not 0 = its samples take the blur slots
    float* meanVariance = nullptr;  // per pixel: a blurred pixel's variance of its samples' mean (refinePixels)

    Refiner(const Scene& s, const Camera& c, const ShadingContext& sc, Image& im, const ByteBuffer& r,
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
            oneMarch = true;
            for (const View& v : views) oneMarch &= usePackets(*v.scene) && sameButEye(v.pm, pm);
        }
    }

    /// One traced and shaded sample.
    struct Sample {
        Vec4 dir;
        uint8_t view = 0;   // into views
        uint16_t square = 0;  // the pixel's cone group and 8x8 square in its tile (blur slots' cones)
        double t = INFINITY;  // +inf: missed
        uint8_t cut = CUT_NONE;  // hit at t = near: who cut the set there (render/march.h)
        Vec3 color{0};
        Vec4 normal{0}, point{0};
    };

    /// A thread's batch scratch for N samples (core/huge_pages.h: threadScratch), too much for a
    /// worker's stack: tile()'s samples, their offsets, directions and stretches, and
    /// shadeView()'s hits' inputs and results. Some 1.8 MB in one huge page at REFINE_BATCH; a
    /// blurred frame's larger one is its own, so a sharp frame touches no more memory.
    template <int N>
    struct BatchScratch {
        Sample samples[N];
        SampleOffset offsets[N];
        double rays[size_t(N) * 6];
        uint8_t spanOk[N];
        ShadeInput inputs[N];
        ShadeResult results[N];
    };
    static_assert(sizeof(BatchScratch<REFINE_BATCH>) <= size_t(2) << 20, "one huge page");
    /// This frame's batch scratch: its arrays and their length.
    struct ScratchRef {
        int cap;
        Sample* samples;
        SampleOffset* offsets;
        double* rays;
        uint8_t* spanOk;
        ShadeInput* inputs;
        ShadeResult* results;
    };
    template <int N>
    static ScratchRef scratchOf() {
        BatchScratch<N>& s = threadScratch<BatchScratch<N>>();
        return {N, s.samples, s.offsets, s.rays, s.spanOk, s.inputs, s.results};
    }
    ScratchRef scratch() const { return blur ? scratchOf<BLUR_BATCH>() : scratchOf<REFINE_BATCH>(); }
    /// A batch's most samples.
    int capacity() const { return blur ? BLUR_BATCH : REFINE_BATCH; }
    /// A thread's kept vector `v` of at least n elements (grown, never shrunk, so a sharp frame's
    /// threads touch no more than its batches need).
    template <class T>
    static T* atLeast(std::vector<T>& v, size_t n) {
        if (v.size() < n) v.resize(n);
        return v.data();
    }

    /// A batch's rays for the packet marcher, as gatherRays leaves them: per ray the float
    /// direction, stretch, cone start (ts) and eye (ox .. ow: several views' rays in one call),
    /// its sample's slot, the clip that cuts it at t0 (clipBy) and its second stretch (cut.remove).
    /// marchPacket's outputs th and cut.
    struct RayArrays {
        float *dx, *dy, *dz, *dw, *t0, *t1, *ts, *th, *ox, *oy, *oz, *ow;
        int* slotOf;
        uint8_t *cut, *clipBy, *has2;
        KeptSpan* second;
        /// The arrays from ray `at` on.
        RayArrays from(size_t at) const {
            auto f = [&](float* p) { return p ? p + at : nullptr; };
            return {f(dx), f(dy), f(dz), f(dw),       f(t0),    f(t1),       f(ts),     f(th),      f(ox),
                    f(oy), f(oz), f(ow), slotOf + at, cut + at, clipBy + at, has2 + at, second + at};
        }
    };
    /// What gatherRays found of one view's rays.
    struct Gathered {
        size_t n = 0;            // rays that can meet the set
        bool anySecond = false;  // one has a second stretch
        bool starts = false;     // ts holds their cone starts
    };

    /// Traces and shades the samples at `slots` (indices into `smp`, whose dir is set); passes
    /// go to pass[slot * passCount ...]. Returns the applications of f spent.
    /// With `known`, view 0's samples' stretches (KnownSpans).
    uint64_t trace(const int* slots, int count, const int* blockOfSlot, const float* coneOut, Sample* smp, float* pass,
                   uint64_t& secondary, const KnownSpans* known) const {
        if (views.size() == 1)
            return traceView(views[0], slots, count, blockOfSlot, coneOut, smp, pass, secondary, false, true, known);
        // The samples by view (a counting sort keeps each view's in order).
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
        if (oneMarch) {
            iters += traceViews(order, start, blockOfSlot, coneOut, smp, pass, secondary, !lensOnly, known);
        } else {
            for (int v = 0; v < V; ++v)
                if (start[v + 1] > start[v])
                    iters += traceView(views[size_t(v)], order + start[v], start[v + 1] - start[v], blockOfSlot,
                                       v == 0 ? coneOut : nullptr, smp, pass, secondary, v > 0, !lensOnly,
                                       v == 0 ? known : nullptr);
        }
        if (lensOnly) iters += shadeView(views[0], order, count, smp, pass, secondary);
        return iters;
    }

    /// trace() for the views of a blurred frame whose marches differ only in their eyes
    /// (oneMarch): each view's rays gathered as traceView does, all of them marched in one packet
    /// run with per-ray eyes (fuller packets than one run a view), then each view's second
    /// stretches, close-ups and shading as traceView's. Each ray's march is what it is in its
    /// view's own run. order[start[v] .. start[v + 1]) are view v's samples.
    uint64_t traceViews(const int* order, const int* start, const int* blockOfSlot, const float* coneOut, Sample* smp,
                        float* pass, uint64_t& secondary, bool shade, const KnownSpans* known) const {
        constexpr int MAXRAYS = BLUR_BATCH;
        constexpr int V = BLUR_SLOTS + 1;
        alignas(64) float dx[MAXRAYS], dy[MAXRAYS], dz[MAXRAYS], dw[MAXRAYS], t0[MAXRAYS], t1[MAXRAYS], ts[MAXRAYS],
            th[MAXRAYS], ox[MAXRAYS], oy[MAXRAYS], oz[MAXRAYS], ow[MAXRAYS];
        int slotOf[MAXRAYS];
        uint8_t cut[MAXRAYS], clipBy[MAXRAYS], has2[MAXRAYS];
        thread_local std::vector<KeptSpan> seconds;
        KeptSpan* second = atLeast(seconds, size_t(capacity()));
        const RayArrays all{dx, dy, dz, dw, t0, t1, ts, th, ox, oy, oz, ow, slotOf, cut, clipBy, has2, second};
        uint64_t iters = 0;
        Gathered got[V];
        size_t at[V + 1] = {};
        bool starts = false, mixed = false, any = false;
        for (int v = 0; v < V; ++v) {
            at[v + 1] = at[v];
            if (start[v + 1] == start[v]) continue;
            const View& view = views[size_t(v)];
            const RayArrays r = all.from(at[v]);
            got[v] = gatherRays(view, order + start[v], start[v + 1] - start[v], blockOfSlot,
                                v == 0 ? coneOut : nullptr, smp, v > 0, v == 0 ? known : nullptr, r, iters);
            for (size_t i = 0; i < got[v].n; ++i)
                r.ox[i] = view.pm.origin[0], r.oy[i] = view.pm.origin[1], r.oz[i] = view.pm.origin[2],
                r.ow[i] = view.pm.origin[3];
            if (got[v].n) mixed |= any && got[v].starts != starts, starts = got[v].starts, any = true;
            at[v + 1] += got[v].n;
        }
        const size_t n = at[V];
        if (n && !mixed) {
            iters += marchPacket(views[0].pm,
                                 RayBatch{n, dx, dy, dz, dw, t0, t1, starts ? ts : nullptr, th, cut, ox, oy, oz, ow});
        } else if (n) {  // some views' rays with cone starts, some without: a run each, from its eye
            for (int v = 0; v < V; ++v)
                if (got[v].n) iters += marchRays(views[size_t(v)], got[v], all.from(at[v]));
        }
        for (int v = 0; v < V; ++v) {
            if (start[v + 1] == start[v]) continue;
            const View& view = views[size_t(v)];
            if (got[v].n) iters += keepHits(view, got[v], all.from(at[v]), smp);
            const int* slots = order + start[v];
            const int count = start[v + 1] - start[v];
            closeUps(view, slots, count, smp, iters);
            if (shade) iters += shadeView(view, slots, count, smp, pass, secondary);
        }
        return iters;
    }

    /// trace() for samples of one view.
    /// With groupCone, one cone around all the samples (a blur slot's, from its own eye) starts them.
    /// With `known` (view 0 only), the samples' stretches come from it instead of rayIntervals.
    uint64_t traceView(const View& view, const int* slots, int count, const int* blockOfSlot, const float* coneOut,
                       Sample* smp, float* pass, uint64_t& secondary, bool groupCone = false, bool shade = true,
                       const KnownSpans* known = nullptr) const {
        constexpr int MAXRAYS = BLUR_BATCH;
        const size_t cap = size_t(capacity());
        const Camera& vcam = *view.cam;
        const MarchSetup& vsetup = *view.setup;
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
            alignas(64) float dx[MAXRAYS], dy[MAXRAYS], dz[MAXRAYS], dw[MAXRAYS], t0[MAXRAYS], t1[MAXRAYS], ts[MAXRAYS],
                th[MAXRAYS];
            int slotOf[MAXRAYS];
            uint8_t cut[MAXRAYS], clipBy[MAXRAYS], has2[MAXRAYS];
            // cut.remove: overlap: the stretch past the removed region. Kept per thread: KeptSpan's
            // default initialisers would clear 24 KB a batch, cut or not.
            thread_local std::vector<KeptSpan> seconds;
            KeptSpan* second = atLeast(seconds, cap);
            const RayArrays r{dx,      dy,      dz,      dw,     t0,  t1,     ts,   th,    nullptr,
                              nullptr, nullptr, nullptr, slotOf, cut, clipBy, has2, second};
            const Gathered got = gatherRays(view, slots, count, blockOfSlot, coneOut, smp, groupCone, known, r, iters);
            if (got.n) iters += marchRays(view, got, r) + keepHits(view, got, r, smp);
        }
        closeUps(view, slots, count, smp, iters);
        if (!shade) return iters;
        return iters + shadeView(view, slots, count, smp, pass, secondary);
    }

    /// The packet rays of one view's samples at `slots` into r (as many as can meet the set,
    /// each with its stretch and, with coneOut or groupCone's cones, its cone start); clears
    /// every sample's hit. Adds the cones' applications of f to iters.
    Gathered gatherRays(const View& view, const int* slots, int count, const int* blockOfSlot, const float* coneOut,
                        Sample* smp, bool groupCone, const KnownSpans* known, const RayArrays& r,
                        uint64_t& iters) const {
        const size_t cap = size_t(capacity());
        const Camera& vcam = *view.cam;
        const MarchSetup& vsetup = *view.setup;
        float *dx = r.dx, *dy = r.dy, *dz = r.dz, *dw = r.dw, *t0 = r.t0, *t1 = r.t1, *ts = r.ts;
        int* slotOf = r.slotOf;
        uint8_t *clipBy = r.clipBy, *has2 = r.has2;
        KeptSpan* second = r.second;
        Gathered got;
        // A blur slot's stretches, where they are the sphere clip alone, in one rowIntervals
        // call from its eye (rayIntervals' bits), indexed as `slots`; the kept vectors grow only
        // for views that take them.
        thread_local std::vector<double> viewRays;
        thread_local std::vector<uint8_t> viewOks;
        const bool rowSpans = !known && sphereClipOnly(vsetup);
        double *vt0 = nullptr, *vt1 = nullptr;
        uint8_t* viewOk = nullptr;
        if (rowSpans) {
            double* vx = atLeast(viewRays, cap * 6);
            viewOk = atLeast(viewOks, cap);
            vt0 = vx + cap * 4, vt1 = vt0 + cap;
            double *vy = vx + cap, *vz = vy + cap, *vw = vz + cap;
            for (int i = 0; i < count; ++i) {
                const Vec4& d = smp[slots[i]].dir;
                vx[i] = d.x, vy[i] = d.y, vz[i] = d.z, vw[i] = d.w;
            }
            rowIntervals(vsetup, vcam.eye, count, vx, vy, vz, vw, vt0, vt1, viewOk);
        }
        // Rays that can meet the set; each starts where its pixel's cone chain ended.
        size_t n = 0;
        for (int i = 0; i < count; ++i) {
            Sample& sm = smp[slots[i]];
            sm.t = INFINITY;
            sm.cut = CUT_NONE;
            const Vec4& d = sm.dir;
            double a, e;
            if (known) {
                if (!known->ok[slots[i]]) continue;
                a = known->t0[slots[i]], e = known->t1[slots[i]];
                clipBy[n] = CUT_NEAR, has2[n] = 0;
            } else if (rowSpans) {
                if (!viewOk[i]) continue;
                a = vt0[i], e = vt1[i];
                clipBy[n] = CUT_NEAR, has2[n] = 0;
            } else {
                KeptSpan spans[2];
                const int spanCount = rayIntervals(vsetup, vcam.eye, d, spans);
                if (!spanCount) continue;
                a = spans[0].t0, e = spans[0].t1;
                clipBy[n] = spans[0].code;
                has2[n] = spanCount > 1;
                if (spanCount > 1) second[n] = spans[1], got.anySecond = true;
            }
            dx[n] = float(d.x), dy[n] = float(d.y), dz[n] = float(d.z), dw[n] = float(d.w);
            t0[n] = float(a), t1[n] = float(e);
            if (coneOut) ts[n] = coneOut[blockOfSlot[slots[i]]];
            slotOf[n] = slots[i];
            ++n;
        }
        got.n = n;
        got.starts = coneOut != nullptr;
        if (n && groupCone && view.pm.skipEmpty) {
            // A blur slot's samples share its eye: one cone around those of each 8x8 square
            // (a square's pixels share their slots, render/lens.h), all chained at once.
            constexpr int SQUARES = TILE_SQUARES * CONE_GROUPS;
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
            alignas(64) float ax[SQUARES], ay[SQUARES], az[SQUARES], aw[SQUARES], sp[SQUARES], a0[SQUARES], a1[SQUARES],
                out[SQUARES];
            for (int q = 0; q < SQUARES; ++q) {
                const int c = coneOf[q];
                if (c < 0) continue;
                ax[c] = float(sum[q].x), ay[c] = float(sum[q].y), az[c] = float(sum[q].z), aw[c] = float(sum[q].w);
                sp[c] = coneSpread(widest[q] + 1e-6);  // the float directions' rounding
                a0[c] = float(lo[q]), a1[c] = float(hi[q]);
            }
            iters += coneStart(view.pm, ConeBatch{size_t(cones), ax, ay, az, aw, sp, a0, a1, out});
            for (size_t i = 0; i < n; ++i) ts[i] = out[coneOf[smp[slotOf[i]].square]];
            got.starts = true;
        }
        return got;
    }

    /// One packet run of a view's gathered rays from its eye; returns f's applications.
    static uint64_t marchRays(const View& view, const Gathered& got, const RayArrays& r) {
        return marchPacket(
            view.pm, RayBatch{got.n, r.dx, r.dy, r.dz, r.dw, r.t0, r.t1, got.starts ? r.ts : nullptr, r.th, r.cut});
    }

    /// After the march of a view's gathered rays: their second stretches (cut.remove), then the
    /// hits into their samples. Returns the second stretches' applications of f.
    static uint64_t keepHits(const View& view, const Gathered& got, const RayArrays& r, Sample* smp) {
        uint64_t iters = 0;
        if (got.anySecond)
            iters += marchSecondSpans(view.pm, got.n, r.dx, r.dy, r.dz, r.dw, r.second, r.has2, r.th, r.cut, r.clipBy);
        for (size_t i = 0; i < got.n; ++i)
            if (std::isfinite(r.th[i]))
                smp[r.slotOf[i]].t = r.th[i], smp[r.slotOf[i]].cut = r.cut[i] ? r.clipBy[i] : CUT_NONE;
        return iters;
    }

    /// Close-ups: the hits whose pixel the float packets (or the grid) do not resolve, again in double.
    void closeUps(const View& view, const int* slots, int count, Sample* smp, uint64_t& iters) const {
        const Camera& vcam = *view.cam;
        const MarchSetup& vsetup = *view.setup;
        const HitPrecision precision = hitPrecision(*view.scene, vcam, vsetup);
        for (int i = 0; i < count; ++i) {
            Sample& sm = smp[slots[i]];
            if (!precision.remarch(sm.t)) continue;
            const RayHit h = closeUpHit(precision, vsetup, vcam.eye, sm.dir, sm.t, sm.cut, iters);
            sm.t = h.hit ? h.t : INFINITY;
            sm.cut = h.hit ? h.cut : CUT_NONE;
        }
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
        const ScratchRef sc = scratch();
        ShadeInput* inputs = sc.inputs;
        ShadeResult* results = sc.results;
        int hitSlot[MAXRAYS], hits = 0;
        uint8_t needNormal[MAXRAYS];
        // The misses' directions along the view's up and forward axes, for the background in float
        // lanes (missColors) after the loop.
        thread_local std::vector<float> missUps, missForwards;
        thread_local std::vector<int> missSlots;
        const size_t cap = size_t(capacity());
        float* missUp = atLeast(missUps, cap);
        float* missForward = atLeast(missForwards, cap);
        int* missSlot = atLeast(missSlots, cap);
        int misses = 0;
        for (int i = 0; i < count; ++i) {
            Sample& sm = smp[slots[i]];
            if (!std::isfinite(sm.t)) {
                missUp[size_t(misses)] = float(glm::dot(sm.dir, vctx.cam.up));
                missForward[size_t(misses)] = float(glm::dot(sm.dir, vctx.cam.forward));
                missSlot[size_t(misses++)] = slots[i];
                if (passes) std::fill_n(pass + size_t(slots[i]) * passCount, passCount, 0.0f);
                continue;
            }
            ShadeInput& in = inputs[hits];
            in.point = views[sm.view].cam->eye + sm.t * sm.dir;
            in.dir = sm.dir;
            in.t = sm.t;
            // The cut face's normal (the near clip's or the plane's) where it cuts, as for the centres.
            in.normal = sm.cut ? cutNormal(vsetup.cuts, vcam, sm.cut) : -vcam.forward;
            in.cut = sm.cut;
            needNormal[hits] = !sm.cut;
            hitSlot[hits++] = slots[i];
        }
        if (misses) {
            thread_local std::vector<Vec3> bgs;
            Vec3* bg = atLeast(bgs, cap);
            missColors(vctx, size_t(misses), missUp, missForward, bg);
            for (int k = 0; k < misses; ++k) smp[missSlot[size_t(k)]].color = bg[size_t(k)];
        }
        shadeAtLevels(vctx, vcam, inputs, size_t(hits), needNormal, true, results, iters);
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
        float centre[3];  // the centre's colour in the comparison's perceptual scale, once
        for (int ch = 0; ch < 3; ++ch) centre[ch] = gamma2(c[ch]);
        for (int s = 0; s < k; ++s) {
            if (std::isfinite(smp[s].t) != hit) return true;
            if (depth && hit && std::abs(smp[s].t - t) > jump) return true;
            for (int ch = 0; ch < 3; ++ch)
                if (std::abs(gamma2(float(smp[s].color[ch])) - centre[ch]) > float(REFINE_CONTRAST)) return true;
        }
        return false;
    }

    /// The cascade's test of a refined pixel (render/cascade.h), its centre colour `px` and its k
    /// samples smp/offsets, `hitMean` the mean of its `hits` > 0 hit samples: whether that mean
    /// ends more than movedContrast (gamma-2, in a channel) from the centre; then `out` gets the
    /// hits' mean offset, each weighted by how far it ends from the centre (where the unseen
    /// feature lies). Hits only, from a hit centre: the background (0 where image.background is
    /// transparent) decides nothing, so both frames cascade alike.
    static bool movedFrom(const float* px, const Vec3& hitMean, const Sample* smp, const SampleOffset* offsets,
                          int k, double movedContrast, MovedPixel& out) {
        const float centre[3] = {gamma2(px[0]), gamma2(px[1]), gamma2(px[2])};
        bool far = false;
        for (int ch = 0; ch < 3; ++ch) far |= std::abs(gamma2(float(hitMean[ch])) - centre[ch]) > float(movedContrast);
        if (!far) return false;
        double wx = 0, wy = 0, w = 0;
        for (int s = 0; s < k; ++s) {
            if (!std::isfinite(smp[s].t)) continue;
            float off = 0;
            for (int ch = 0; ch < 3; ++ch) off = std::max(off, std::abs(gamma2(float(smp[s].color[ch])) - centre[ch]));
            wx += off * offsets[s].dx, wy += off * offsets[s].dy, w += off;
        }
        out.dx = float(w > 0 ? wx / w : 0), out.dy = float(w > 0 ? wy / w : 0);
        return true;
    }

    /// Refines the marked pixels of one tile; returns the applications of f spent and adds the
    /// samples traced to `traced`, the shadow rays and occlusion taps to `secondary`.
    /// With `moved`, the tile's pixels that moved more than movedContrast from their centre.
    uint64_t tile(int x0, int y0, int x1, int y1, uint64_t& traced, uint64_t& secondary,
                  std::vector<MovedPixel>* moved = nullptr, double movedContrast = 0) const {
        constexpr int MAXRAYS = BLUR_BATCH;
        const int S = samples, first = firstStage(S);
        const int perBatch = std::max(1, capacity() / S);
        // A cone group's pixels (the whole batch's without blur slots).
        const int perGroup = blur ? std::max(1, CONE_BATCH / S) : perBatch;
        const ScratchRef sc = scratch();
        J4D_CHECK(perBatch * S <= sc.cap);
        Sample* smp = sc.samples;
        SampleOffset* offsets = sc.offsets;
        int slots[MAXRAYS], blockOfSlot[MAXRAYS], bx[MAXRAYS], by[MAXRAYS], taken[MAXRAYS];
        Vec4 axes[MAXRAYS];
        alignas(64) float cx[MAXRAYS], cy[MAXRAYS], cz[MAXRAYS], cw[MAXRAYS], spread[MAXRAYS], c0[MAXRAYS], c1[MAXRAYS],
            cOut[MAXRAYS];
        std::vector<float> pass(passes ? size_t(perBatch * S) * passCount : 0);
        uint64_t iters = 0;
        static_assert((REFINE_TILE / 8) * (REFINE_TILE / 8) <= ConeLevel::MAX, "a refinement tile's 8x8 squares");
        thread_local ConeLevel squares;  // some 5 KB
        int squareOf[MAXRAYS];
        bool blurPx[MAXRAYS], guard[MAXRAYS], whole[MAXRAYS];  // whole: no second stage
        // The frame's samples' directions in components and their stretches (KnownSpans), per slot.
        const int cap = sc.cap;
        double *rx = sc.rays, *ry = rx + cap, *rz = ry + cap, *rw = rz + cap, *spanT0 = rw + cap, *spanT1 = spanT0 + cap;
        uint8_t* spanOk = sc.spanOk;
        const bool sphereOnly = sphereClipOnly(setup);
        const KnownSpans knownSpans{spanT0, spanT1, spanOk};
        const KnownSpans* known = sphereOnly ? &knownSpans : nullptr;

        // Sample s of batch pixel b through its blur slot: the slot's scene, eye and lens shift.
        // Its direction before normalisation goes to the pending rows; normalizePending, before
        // a trace, gives the slots their unit directions in one vectorised loop.
        thread_local std::vector<double> pendingRows;
        double *nx = atLeast(pendingRows, size_t(cap) * 4), *ny = nx + cap, *nz = ny + cap, *nw = nz + cap;
        int pendingSlot[MAXRAYS], pending = 0;
        // A blurred batch pixel's slot hashes and cone square, once for all its samples.
        struct BlurPixel {
            PixelBlurSlots slots;
            uint16_t square = 0;
        };
        thread_local std::vector<BlurPixel> blurPixels;
        BlurPixel* blurPixel = atLeast(blurPixels, size_t(perBatch));
        auto blurDir = [&](int b, int s) {
            const int slot = b * S + s, k = blurPixel[b].slots.slot(s, S);
            const SampleOffset& o = offsets[slot];
            smp[slot].view = uint8_t(1 + k);
            smp[slot].square = blurPixel[b].square;
            const Vec4 v = blurRayToWorld(*blur->views[size_t(k)], bx[b] + o.dx, by[b] + o.dy);
            nx[pending] = v.x, ny[pending] = v.y, nz[pending] = v.z, nw[pending] = v.w;
            pendingSlot[pending++] = slot;
        };
        auto normalizePending = [&] {
            normalizeRows(pending, nx, ny, nz, nw);
            for (int i = 0; i < pending; ++i) smp[pendingSlot[i]].dir = Vec4(nx[i], ny[i], nz[i], nw[i]);
            pending = 0;
        };
        auto flush = [&](int batch) {
            int count = 0;
            for (int b = 0; b < batch; ++b) {
                axes[b] = glm::normalize(cam.toWorld(cam.screen(bx[b], by[b])));
                blurPx[b] = blurred && blurred[img.index(bx[b], by[b])];
                // A motion-blurred detail pixel's first stage is two samples, in opposite halves
                // of the shutter (render/lens.h): where they agree with the centre, the surface
                // moves smoothly under it and they are its value (the orbit's blurred frame -21%
                // iterations against four). A lens spreads in two dimensions: four, as for detail.
                const size_t i = img.index(bx[b], by[b]);
                const Refine mark = Refine(refine[i]);
                int k0 = blurPx[b] && first == 4 && !blur->lens && mark == Refine::Detail ? 2 : first;
                // A blurred edge takes all its samples whatever its first stage shows: in one go
                // (one set of positions, fuller packets, one shading pass). One in the guard band
                // around the edges (render/blur.h: BLUR_GUARD) takes the first stage and goes on
                // where it disagrees.
                guard[b] = blurPx[b] && (blurred[i] & BLUR_GUARD);
                if (blurPx[b] && mark == Refine::Edge && !guard[b]) k0 = S;
                // One over an uneven stretch of the image (BLUR_UNEVEN) takes half its samples at once.
                const bool uneven = blurPx[b] && mark == Refine::Detail && !blur->lens && (blurred[i] & BLUR_UNEVEN);
                if (uneven) k0 = motionDetail(S);
                // One whose depth steps off its surface (BLUR_STEPPED): one in each quarter first.
                if (blurPx[b] && mark == Refine::Detail && !blur->lens && (blurred[i] & BLUR_STEPPED)) k0 = first;
                whole[b] = k0 == S || uneven;
                if (blurPx[b])
                    blurPixel[b] = {PixelBlurSlots(bx[b], by[b]),
                                    uint16_t((b / perGroup) * TILE_SQUARES + ((by[b] - y0) / 8) * (REFINE_TILE / 8) +
                                             (bx[b] - x0) / 8)};
                // A blurred pixel's positions for its first stage only (its cone needs no others).
                pixelSamples(bx[b], by[b], S, scene.image.filter, offsets + b * S, blurPx[b] ? k0 : S);
                const int at = b * S;
                if (!blurPx[b]) sampleRays(cam, bx[b], by[b], offsets + at, S, rx + at, ry + at, rz + at, rw + at);
                for (int s = 0; s < S; ++s) {
                    const int slot = b * S + s;
                    if (blurPx[b]) {
                        // Its own time and lens point: the slot's scene and camera (render/lens.h);
                        // its direction when it is traced (blurDir), as most stop early.
                        if (s < k0) blurDir(b, s);
                    } else {
                        smp[slot].view = 0;
                        smp[slot].dir = Vec4(rx[slot], ry[slot], rz[slot], rw[slot]);
                    }
                    blockOfSlot[slot] = b;
                    if (s < k0) slots[count++] = slot;
                }
                taken[b] = k0;
            }
            // The frame's samples' stretches in one call (a blurred pixel's slots get numbers no one reads).
            if (sphereOnly) rowIntervals(setup, cam.eye, batch * S, rx, ry, rz, rw, spanT0, spanT1, spanOk);
            // One cone per pixel around all of its samples, chained once for both stages, after a
            // cone per 8x8 square around the samples of the batch's pixels in it (ConeLevel: each
            // pixel's chain starts where its square's ended; docs/render-tuning.md).
            const float* coneOut = nullptr;
            if (pm.skipEmpty && usePackets(scene)) {
                // Each cone group's squares chained on their own: its pixels' cones are those of a
                // batch of its own (CONE_BATCH).
                int cones = 0;
                for (int g0 = 0; g0 < batch; g0 += perGroup) {
                    const int g1 = std::min(batch, g0 + perGroup);
                    squares.start(cam, x0, y0, x1, y1, 8);
                    for (int b = g0; b < g1; ++b) {
                        double widest = 0, lo = INFINITY, hi = 0;
                        const int square = squares.of(bx[b], by[b]);
                        // A blurred pixel's rays start elsewhere than the frame's eye: no cone for it.
                        if (known && !blurPx[b]) {
                            // The same maxima and minima from the rows, in registers (squares.add's
                            // through memory held each sample up): the square's share merged once.
                            const int at = b * S;
                            const Vec4 p = axes[b], q = squares.axis[square];
                            double squareWidest = 0;
                            for (int s = at; s < at + S; ++s) {
                                if (!spanOk[s]) continue;
                                // coneLean2 (glm::dot's order) to the pixel's axis and to the square's.
                                const double dp = (rx[s] * p.x + ry[s] * p.y) + (rz[s] * p.z + rw[s] * p.w);
                                const double dq = (rx[s] * q.x + ry[s] * q.y) + (rz[s] * q.z + rw[s] * q.w);
                                widest = std::max(widest, 2.0 - 2.0 * dp);
                                squareWidest = std::max(squareWidest, 2.0 - 2.0 * dq);
                                lo = std::min(lo, spanT0[s]), hi = std::max(hi, spanT1[s]);
                            }
                            squares.merge(square, squareWidest, lo, hi);
                        }
                        for (int s = 0; s < (blurPx[b] || known ? 0 : S); ++s) {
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
                    if (g1 - g0 > 1) {
                        iters += squares.chain(pm);
                        for (int b = g0; b < g1; ++b) c0[b] = std::min(std::max(c0[b], squares.out[squareOf[b]]), c1[b]);
                    }
                }
                iters += coneStart(pm, ConeBatch{size_t(cones), cx, cy, cz, cw, spread, c0, c1, cOut});
                coneOut = cOut;
            }
            normalizePending();
            iters += trace(slots, count, blockOfSlot, coneOut, smp, pass.data(), secondary, known);
            if (first < S) {
                count = 0;
                for (int b = 0; b < batch; ++b) {
                    const size_t i = img.index(bx[b], by[b]);
                    if (whole[b]) continue;
                    const bool detail = Refine(refine[i]) == Refine::Detail;
                    if ((detail || guard[b]) &&
                        !disagree(smp + b * S, taken[b], &img.rgba[i * 4], img.depth[i], !blurPx[b]))
                        continue;
                    const int all = blurPx[b] && detail && !blur->lens ? motionDetail(S) : S;
                    if (blurPx[b]) pixelSamples(bx[b], by[b], S, scene.image.filter, offsets + b * S, all, taken[b]);
                    for (int s = taken[b]; s < all; ++s) {
                        if (blurPx[b]) blurDir(b, s);
                        slots[count++] = b * S + s;
                    }
                    taken[b] = all;
                }
                normalizePending();
                iters += trace(slots, count, blockOfSlot, coneOut, smp, pass.data(), secondary, known);
            }
            for (int b = 0; b < batch; ++b) {
                const int k = taken[b];
                traced += uint64_t(k);
                Vec3 color(0), hitColor(0);  // all samples' sum, the hits'
                int hits = 0;
                const Sample* nearest = nullptr;
                for (int s = 0; s < k; ++s) {
                    const Sample& sm = smp[b * S + s];
                    color += sm.color;
                    if (!std::isfinite(sm.t)) continue;
                    hitColor += sm.color;
                    ++hits;
                    if (!nearest || sm.t < nearest->t) nearest = &sm;
                }
                float* px = img.pixel(bx[b], by[b]);
                const double inv = 1.0 / k;
                const size_t at = img.index(bx[b], by[b]);
                MovedPixel m{uint32_t(at), 0, 0};
                // The centre's colour is still px's.
                if (moved && !blurPx[b] && hits > 0 && std::isfinite(img.depth[at]) &&
                    movedFrom(px, hitColor / double(hits), smp + b * S, offsets + b * S, k, movedContrast, m))
                    moved->push_back(m);
                px[0] = float(color.r * inv), px[1] = float(color.g * inv), px[2] = float(color.b * inv);
                if (meanVariance && blurPx[b]) {
                    double sq = 0;  // the samples' squared distances from their mean
                    for (int s = 0; s < k; ++s) {
                        const Vec3 d = smp[b * S + s].color - color * inv;
                        sq += d.r * d.r + d.g * d.g + d.b * d.b;
                    }
                    // Written for every such pixel (one sample: no spread), so none keeps an
                    // earlier frame's value.
                    meanVariance[img.index(bx[b], by[b])] = k > 1 ? float(sq / (double(k - 1) * k)) : 0.0f;
                }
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

/// The refinement tiles, those with the most marked pixels first (ties row by row): a few tiles
/// hold most of a frame's marks, and one of them taken last left the other threads waiting.
std::vector<int> costliestFirst(const Camera& cam, const ByteBuffer& refine) {
    const int columns = (cam.width + REFINE_TILE - 1) / REFINE_TILE, rows = (cam.height + REFINE_TILE - 1) / REFINE_TILE;
    std::vector<int> marked(size_t(columns) * rows, 0), order(marked.size());
    for (int y = 0; y < cam.height; ++y) {
        const uint8_t* row = refine.data() + size_t(y) * cam.width;
        int* counts = marked.data() + size_t(y / REFINE_TILE) * columns;
        for (int c = 0; c < columns; ++c) {
            const int x0 = c * REFINE_TILE, x1 = std::min(x0 + REFINE_TILE, cam.width);
            int n = 0;
            for (int x = x0; x < x1; ++x) n += row[x] != 0;  // a tile's row: a loop the compiler vectorises
            counts[c] += n;
        }
    }
    for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return marked[a] > marked[b]; });
    return order;
}

}  // namespace

RefineCounts refinePixels(const Scene& scene, const Camera& cam, const ShadingContext& ctx, Image& img,
                          const ByteBuffer& refine, bool passes, const BlurFrame* blur,
                          const uint8_t* blurMarks, const RenderOptions& opt, float* spread,
                          std::vector<MovedPixel>* moved, double movedContrast) {
    Refiner refiner(scene, cam, ctx, img, refine, passes, blur, blurMarks);
    refiner.meanVariance = spread;
    std::atomic<uint64_t> shadeIters{0}, traced{0}, secondary{0};
    std::mutex movedLock;
    forTilesInOrder(cam.width, cam.height, opt.threads, opt.cancel, costliestFirst(cam, refine), [&](int x0, int y0, int x1, int y1) {
        uint64_t n = 0, sec = 0;
        std::vector<MovedPixel> local;  // allocates only where a pixel moved
        shadeIters += refiner.tile(x0, y0, x1, y1, n, sec, moved ? &local : nullptr, movedContrast);
        if (moved && !local.empty()) {
            std::lock_guard<std::mutex> hold(movedLock);
            moved->insert(moved->end(), local.begin(), local.end());
        }
        traced += n;
        secondary += sec;
    }, REFINE_TILE);
    return {shadeIters.load(), traced.load(), secondary.load()};
}

RefineCounts refineFew(const Scene& scene, const Camera& cam, const ShadingContext& ctx, Image& img,
                       const ByteBuffer& refine, const std::vector<uint32_t>& pixels, bool passes,
                       std::vector<MovedPixel>* moved, double movedContrast, const std::atomic<bool>* cancel) {
    Refiner refiner(scene, cam, ctx, img, refine, passes);
    const int columns = (cam.width + REFINE_TILE - 1) / REFINE_TILE;
    std::vector<int> tiles;
    tiles.reserve(pixels.size());
    for (uint32_t i : pixels)
        tiles.push_back(int(i / uint32_t(cam.width)) / REFINE_TILE * columns + int(i % uint32_t(cam.width)) / REFINE_TILE);
    std::sort(tiles.begin(), tiles.end());
    tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
    RefineCounts total;
    for (int t : tiles) {
        if (cancel && cancel->load(std::memory_order_relaxed)) throw Interrupted();
        const int x0 = (t % columns) * REFINE_TILE, y0 = (t / columns) * REFINE_TILE;
        total.iterations += refiner.tile(x0, y0, std::min(x0 + REFINE_TILE, cam.width),
                                         std::min(y0 + REFINE_TILE, cam.height), total.traced, total.secondary,
                                         moved, movedContrast);
    }
    return total;
}

}  // namespace j4d
