// The packet marcher with lane refill (render/march_simd.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/march_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>
#include <vector>

#include "fractal/detail.h"  // DETAIL_LOG2_FLOOR
#include "fractal/julia.h"   // CertConst, CERT_GO_ON
#include "render/march_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"
#include "render/lanes-inl.h"
#include "render/orbit-inl.h"
#include "render/certificate-inl.h"
#include "render/lane_refill-inl.h"
#include "render/level-inl.h"

/// Rays (or cones) with a value each, appended in the order found: ray[i] and t[i], and for
/// the found rays, step[i] (bisect()'s first move is step[i] / 2). Each array holds a whole packet
/// past `n` (the appends store whole packets), and an item is appended at most once, so `items
/// + lanes` entries always suffice.
struct RayList {
    std::vector<int32_t> ray;
    std::vector<float> t, step;
    size_t n = 0;
    void start(size_t items, size_t lanes) {
        if (ray.size() < items + lanes) ray.resize(items + lanes), t.resize(items + lanes), step.resize(items + lanes);
        n = 0;
    }
    /// Appends the lanes of m (their items, t and step), packed in lane order: register
    /// compresses, then whole stores.
    template <class D, class M, class V, class VI>
    HWY_INLINE void add(D df, VI items, M m, V tv, V stepv) {
        const hn::RebindToSigned<D> di;
        hn::StoreU(hn::Compress(tv, m), df, t.data() + n);
        hn::StoreU(hn::Compress(stepv, m), df, step.data() + n);
        hn::StoreU(hn::Compress(items, hn::RebindMask(di, m)), di, ray.data() + n);
        n += hn::CountTrue(df, m);
    }
};

/// The post-steps of the rays whose scan found the set, K packets of N lanes at a time: post -
/// 1 orbits a ray, each halving the step and moving toward the surface (back where the point is
/// inside, on where it is outside); the hit is where the last move lands. Every lane takes the
/// same number of steps, so a packet's lanes all stay busy, and the scan's packets keep none of
/// this state. Each lane's arithmetic is its own ray's. Returns f's applications.
/// With EYES each ray's eye is its own, gathered from rays.ox .. ow (RayBatch) as the directions are.
template <class A, int K, bool EYES, class D, class V>
uint64_t bisect(D df, const OrbitConst<V>& c, const LevelConst<V>* level, int post, const RayList& hits,
                const RayBatch& rays, float* tHit) {
    const float *dx = rays.dx, *dy = rays.dy, *dz = rays.dz, *dw = rays.dw;
    using M = hn::Mask<D>;
    const hn::RebindToSigned<D> di;
    using VI = hn::Vec<decltype(di)>;
    const size_t N = hn::Lanes(df), n = hits.n;
    const V half = hn::Set(df, 0.5f);
    uint64_t iterations = 0;
    for (size_t base = 0; base < n; base += N * K) {
        Q4<V> dir[K], eye[K];
        V t[K], step[K];
        M active[K];
        float* none[K] = {};
        size_t from[K], lanes[K];  // packet h holds hits[from[h] ..] in its first lanes[h] lanes
        for (int h = 0; h < K; ++h) {
            from[h] = std::min(n, base + size_t(h) * N), lanes[h] = std::min(N, n - from[h]);
            // Lanes past the last hit gather ray 0's direction and bisect it, unused.
            const VI ray = loadLanes(di, hits.ray.data(), from[h], lanes[h]);
            dir[h] = {hn::GatherIndex(df, dx, ray), hn::GatherIndex(df, dy, ray), hn::GatherIndex(df, dz, ray),
                      hn::GatherIndex(df, dw, ray)};
            if constexpr (EYES)
                eye[h] = {hn::GatherIndex(df, rays.ox, ray), hn::GatherIndex(df, rays.oy, ray),
                          hn::GatherIndex(df, rays.oz, ray), hn::GatherIndex(df, rays.ow, ray)};
            t[h] = loadLanes(df, hits.t.data(), from[h], lanes[h]);
            step[h] = loadLanes(df, hits.step.data(), from[h], lanes[h]);
            active[h] = hn::FirstN(df, lanes[h]);
        }
        for (int m = 1; m < post; ++m) {
            Q4<V> at[K];
            Orbit<M> o[K];
            for (int h = 0; h < K; ++h) at[h] = EYES ? pointAt(eye[h], t[h], dir[h]) : c.at(t[h], dir[h]);
            if (level) {
                M outside[K];
                levelOrbits<K, A>(df, c, *level, at, t, active, iterations, outside);
                for (int h = 0; h < K; ++h) o[h].escaped = outside[h];
            } else {
                orbits<K, A, false>(df, c, at, active, c.bail2, iterations, none, o);
            }
            for (int h = 0; h < K; ++h) {
                step[h] = step[h] * half;
                t[h] = hn::IfThenElse(o[h].escaped, t[h] + step[h], t[h] - step[h]);
            }
        }
        for (int h = 0; h < K; ++h) {
            alignas(64) float out[64];
            hn::Store(t[h], df, out);
            for (size_t i = 0; i < lanes[h]; ++i) tHit[hits.ray[from[h] + i]] = out[i];
        }
    }
    return iterations;
}

/// The rays' grids, set up in whole packets before the scan rather than at each refill (where a
/// lane or two take new rays, and a packet's three divisions served them alone): per ray the
/// grid step dt = (t1 - t0) / z, hybrid's grid steps per unit of radius (perDt), the first grid
/// index k (0, or where the cone start lets the scan begin). The same operations, lane by lane, as
/// a refill took them. Each array holds a whole packet past the last ray.
///
/// detail: pixel (p.detail) grids are uniform in u = L(t) (fractal/detail.h): u0, du and the
/// position u stand where t0, dt and t do, and a sample lies at t = E(u).
struct RayGrids {
    std::vector<float> u0, dt, perDt, k;
    template <class D>
    void set(D df, size_t count, const PacketMarch& p, const float* t0p, const float* t1p, const float* tStartp) {
        const size_t N = hn::Lanes(df);
        if (dt.size() < count + N)
            u0.resize(count + N), dt.resize(count + N), perDt.resize(count + N), k.resize(count + N);
        const auto zero = hn::Zero(df), zRes = hn::Set(df, float(p.zResolution));
        const auto under = hn::Set(df, float(1 - 1.0 / (1 << 20)));
        const auto tMin = hn::Set(df, p.detailTMin), floor = hn::Set(df, float(DETAIL_LOG2_FLOOR));
        for (size_t base = 0; base < count; base += N) {
            const size_t lanes = std::min(N, count - base);
            auto n0 = loadLanes(df, t0p, base, lanes), n1 = loadLanes(df, t1p, base, lanes);
            if (p.detail) n0 = detailLog2V(df, hn::Max(n0, tMin), floor), n1 = detailLog2V(df, n1, floor);
            const auto ndt = (n1 - n0) / zRes;
            auto nk = zero;
            if (tStartp) {
                auto start = loadLanes(df, tStartp, base, lanes);
                if (p.detail) start = detailLog2V(df, hn::Max(start, tMin), floor);
                nk = hn::Max(zero, hn::Ceil((start - n0) / ndt));
            }
            hn::StoreU(n0, df, u0.data() + base);
            hn::StoreU(ndt, df, dt.data() + base);
            hn::StoreU(under / ndt, df, perDt.data() + base);
            hn::StoreU(nk, df, k.data() + base);
        }
    }
};

/// With per-ray eyes (RayBatch::ox) under hybrid: each ray's 64 u |o| (originSlackOf), a whole
/// packet past the last ray.
inline const float* raySlacks(size_t lanes, const RayBatch& rays) {
    thread_local std::vector<float> slack;
    if (slack.size() < rays.count + lanes) slack.resize(rays.count + lanes);
    for (size_t i = 0; i < rays.count; ++i) slack[i] = originSlackOf(rays.ox[i], rays.oy[i], rays.oz[i], rays.ow[i]);
    return slack.data();
}

/// A lane's own eye (EYES: MarchPacketT): the eye and, under hybrid, its 64 u |o|.
template <class V>
struct LaneEyes {
    Q4<V> eye;
    V slack;
};
struct NoLaneEyes {};

/// The packet marcher with lane refill: the rays stream through STREAMS packets of N lanes, and
/// a lane whose ray is done takes the next ray once its packet has a second idle lane
/// (refillThreshold; instead of the whole packet waiting for its slowest ray); the packets'
/// orbits are interleaved (see orbits()). Each lane's arithmetic is its own ray's, in the same
/// order as in a packet of its own, so which lane or packet a ray runs in never changes its result.
/// EYES: each ray's eye is its own (RayBatch::ox .. ow), a lane's as its direction is; the
/// frame's one eye (PacketMarch::origin) compiles without them.
template <class A, bool EYES>
uint64_t MarchPacketT(const PacketMarch& p, const RayBatch& rays) {
    const size_t count = rays.count;
    const float *dx = rays.dx, *dy = rays.dy, *dz = rays.dz, *dw = rays.dw;
    const float *t0p = rays.t0, *t1p = rays.t1, *tStartp = rays.tStart;
    float* tHit = rays.tHit;
    uint8_t* cut = rays.cut;
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    using VI = hn::Vec<decltype(di)>;
    const size_t N = hn::Lanes(df);
    constexpr int STREAMS = 4;  // packets in flight: 4 measured 5% faster a default frame than 2 (shadow rays: no gain past 2)

    const OrbitConst<V> c = orbitConst<A>(df, p);
    const LevelConst<V> lv = levelConst(df, p);
    const LevelConst<V>* level = p.detail ? &lv : nullptr;
    const V one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), zero = hn::Zero(df);
    const V zRes = hn::Set(df, float(p.zResolution));
    // detail: pixel: hybrid's traced orbits go to the deepest level (cutTrace); p.maxIterations
    // is the cones' depth there.
    const int traced = p.detail ? p.levelIterations : p.maxIterations;
    OrbitConst<V> deep = c;
    deep.maxIterations = traced;
    float* traces = p.skipEmpty ? traceBuffer(traced, N * STREAMS) : nullptr;
    const size_t refillBelow = refillThreshold(N);
    const V relaxBy = hn::Set(df, RELAX);

    // One packet's rays: which ray each lane holds (lanes not active hold none), and per lane the
    // direction, the interval, the grid step and grid index k. The sample's grid position is
    // t0 + k dt, taken where it is needed (a vector less to keep, to refill and to update).
    struct Stream : std::conditional_t<EYES, LaneEyes<V>, NoLaneEyes> {
        VI ray;
        float* trace;
        Q4<V> dir;
        V t0, t1, dt, k;
        V perDt;         // hybrid: (1 - 2^-20) / dt, rounded: grid steps per unit of radius, never over
        V cov;           // hybrid: grid samples 0 .. cov are known outside (cones, certificates)
        M active;        // lanes holding a ray whose scan is not finished
        M relax;         // hybrid: the lane may still step past its certificate (RELAX)
    };
    Stream st[STREAMS];
    for (int h = 0; h < STREAMS; ++h) {
        Stream& S = st[h];
        S.ray = hn::Zero(di);
        S.trace = traces ? traces + size_t(h) * (size_t(traced) + 1) * N : nullptr;
        S.dir = {zero, zero, zero, zero};
        if constexpr (EYES) S.eye = {zero, zero, zero, zero}, S.slack = zero;
        S.t0 = S.t1 = S.k = S.cov = zero;
        S.dt = S.perDt = one;
        S.active = S.relax = hn::FirstN(df, 0);
    }
    size_t next = 0;
    uint64_t iterations = 0;

    // Every ray misses until its scan says otherwise: the hits are written as found (at the near
    // clip, and every hit without post-steps) or by bisect(), so a lane that finishes writes nothing.
    std::fill_n(tHit, count, std::numeric_limits<float>::infinity());
    if (cut) std::fill_n(cut, count, uint8_t(0));
    // The rays whose scan found the set, bisected after the scan (bisect()); and those whose hit
    // is known when found (step: 1 for a cut at the near clip, else 0).
    thread_local RayList found_, known_;
    found_.start(count, N);
    known_.start(count, N);
    thread_local RayGrids grid_;
    grid_.set(df, count, p, t0p, t1p, tStartp);
    const float* slacks = EYES && p.skipEmpty ? raySlacks(N, rays) : nullptr;
    const bool pixel = p.detail;
    // The sample at grid position t: E(t) on the pixel grid.
    auto sampleAt = [&](V t) { return pixel ? detailExp2V(df, t) : t; };
    const V pixelSlack = hn::Set(df, 0x1p-16f), quarter = hn::Set(df, 0.25f);
    // Gives idle lanes the next rays, in lane order (takeLanes).
    auto refill = [&](Stream& S) {
        const size_t first = next;
        const uint64_t take = takeLanes(idleLanes(df, S.active), next, count);
        if (!take) return;
        const M in = bitsMask(df, take);
        S.ray = expandIota(di, take, int32_t(first), S.ray);
        S.dir = {expandLanes(df, take, dx + first, S.dir.r), expandLanes(df, take, dy + first, S.dir.i),
                 expandLanes(df, take, dz + first, S.dir.j), expandLanes(df, take, dw + first, S.dir.k)};
        if constexpr (EYES) {
            S.eye = {expandLanes(df, take, rays.ox + first, S.eye.r), expandLanes(df, take, rays.oy + first, S.eye.i),
                     expandLanes(df, take, rays.oz + first, S.eye.j), expandLanes(df, take, rays.ow + first, S.eye.k)};
            if (p.skipEmpty) S.slack = expandLanes(df, take, slacks + first, S.slack);
        }
        S.t0 = expandLanes(df, take, (pixel ? grid_.u0.data() : t0p) + first, S.t0);
        S.t1 = expandLanes(df, take, t1p + first, S.t1);
        S.dt = expandLanes(df, take, grid_.dt.data() + first, S.dt);
        if (p.skipEmpty) S.perDt = expandLanes(df, take, grid_.perDt.data() + first, S.perDt);
        S.k = expandLanes(df, take, grid_.k.data() + first, S.k);
        S.cov = hn::IfThenElse(in, S.k - one, S.cov);
        S.relax = hn::Or(S.relax, in);
        S.active = hn::Or(S.active, hn::AndNot(S.k > zRes, in));
    };

    for (;;) {
        if (!refillStreams(df, st, next, count, refillBelow, refill)) {
            if (next >= count) break;
            continue;  // the rays just taken need no sample (k > z_resolution)
        }
        // One orbit per lane: membership (stop at the bailout) for the plain scan; membership
        // plus the certificate's orbit (on past the escape) for hybrid's.
        Q4<V> at[STREAMS];
        M act[STREAMS];
        V skip[STREAMS], reach[STREAMS], ts[STREAMS];
        float* tr[STREAMS];
        Orbit<M> o[STREAMS];
        for (int h = 0; h < STREAMS; ++h) {
            ts[h] = sampleAt(st[h].t0 + st[h].k * st[h].dt);
            if constexpr (EYES)
                at[h] = pointAt(st[h].eye, ts[h], st[h].dir);
            else
                at[h] = c.at(ts[h], st[h].dir);
            act[h] = st[h].active;
            tr[h] = st[h].trace;
            skip[h] = reach[h] = one;
        }
        if (p.skipEmpty) {
            orbits<STREAMS, A, true>(df, deep, at, act, c.goOn2, iterations, tr, o);
            if (pixel)
                for (int h = 0; h < STREAMS; ++h) o[h].escaped = cutTrace(df, c, lv, ts[h], act[h], o[h].end, tr[h]);
            if (level) {
                // detail: pixel: an escape within floor(nu(1.3 t)) iterations (cutTrace) is an
                // escape at the sample's level. The lanes that did not escape there are decided
                // at their own level; those outside take the certificate cutTrace left them.
                M undecided[STREAMS], outside[STREAMS];
                for (int h = 0; h < STREAMS; ++h) undecided[h] = hn::AndNot(o[h].escaped, st[h].active);
                levelOrbits<STREAMS, A>(df, c, lv, at, ts, undecided, iterations, outside);
                for (int h = 0; h < STREAMS; ++h) o[h].escaped = hn::Or(o[h].escaped, outside[h]);
            }
            // Samples k+1 .. k+skip-1 lie within (skip - 1) dt < x dt <= the usable radius.
            // Written so that inf skips everything and NaN nothing.
            bool anyScanOut = false;
            V t1s[STREAMS], radius[STREAMS], slack[STREAMS];
            for (int h = 0; h < STREAMS; ++h) {
                anyScanOut |= !hn::AllFalse(df, hn::And(st[h].active, o[h].escaped));
                t1s[h] = st[h].t1;
                if constexpr (EYES) slack[h] = st[h].slack;
            }
            if (anyScanOut) {
                certifiedSkips<STREAMS>(df, c, o, tr, t1s, radius, EYES ? slack : nullptr);
                for (int h = 0; h < STREAMS; ++h) {
                    // x: the radius in grid steps. A product with the lane's perDt, not a
                    // division a sample: its rounding (a few u) is inside perDt's 2^-20.
                    // On the pixel grid a radius r covers r / (t + r) of u (E's slope is at most
                    // E), less the rounding of u (2^-16 t).
                    // The pixel grid's certificates hold out to t / 4 (cutTrace).
                    const V rad = pixel ? hn::Min(radius[h], ts[h] * quarter) : radius[h];
                    const V x = pixel ? (rad - pixelSlack * ts[h]) * st[h].perDt / (ts[h] + rad) : rad * st[h].perDt;
                    skip[h] = hn::IfThenElse(x < zRes, hn::Max(one, hn::Ceil(x)),
                                             hn::IfThenElse(x >= zRes, zRes + one, one));
                    // The relaxed step: RELAX times the certified one, where that is a whole
                    // grid step or more and it stays on the grid.
                    const V far = hn::Ceil(x * relaxBy);
                    const M can = hn::And(hn::And(st[h].relax, x >= one),
                                          hn::And(x < zRes, st[h].k + far <= zRes));
                    reach[h] = hn::IfThenElse(can, far, skip[h]);
                }
            }
        } else if (level) {
            M outside[STREAMS];
            levelOrbits<STREAMS, A>(df, c, lv, at, ts, act, iterations, outside);
            for (int h = 0; h < STREAMS; ++h) o[h].escaped = outside[h];
        } else {
            orbits<STREAMS, A, false>(df, c, at, act, c.bail2, iterations, tr, o);
        }
        for (int h = 0; h < STREAMS; ++h) {
            Stream& S = st[h];
            const M scan = S.active;
            const M inside = hn::AndNot(o[h].escaped, S.active);

            // Hybrid's relaxed steps: a sample reached past the last certified one counts only if
            // its own ball reaches back over the gap (samples cov+1 .. k-1); if not, or if it is
            // inside the set, the lane goes back to sample cov+1 and takes one plain step from there.
            M back = hn::FirstN(df, 0);
            if (p.skipEmpty)
                back = hn::And(scan, hn::Or(hn::And(inside, S.k > S.cov + one),
                                            hn::AndNot(inside, S.k - skip[h] > S.cov)));

            // Scanning lanes that found the set: their bisection starts half a step back (and
            // is bisect()'s, below). At the first sample (k = 0, t = near) the near clip cuts
            // the set: the hit is there, a cut.
            const M hit = hn::AndNot(back, hn::And(scan, inside));
            const M atNear = hn::And(hit, S.k == zero);
            if (!hn::AllFalse(df, atNear)) known_.add(df, S.ray, atNear, S.t0, one);
            S.active = hn::AndNot(atNear, S.active);
            const M found = hn::AndNot(atNear, hit);
            if (!hn::AllFalse(df, found)) {
                // The sample's spacing back to the one before: dt, or E(u) - E(u - du).
                const V spacing = pixel ? ts[h] - detailExp2V(df, S.t0 + S.k * S.dt - S.dt) : S.dt;
                if (p.postSteps == 0)
                    known_.add(df, S.ray, found, ts[h], zero);
                else
                    found_.add(df, S.ray, found, ts[h] - spacing * half, spacing * half);
            }
            S.active = hn::AndNot(found, S.active);

            // Scanning lanes still outside: the next grid sample, or further by the certificate.
            const M miss = hn::AndNot(back, hn::AndNot(inside, scan));
            if (p.skipEmpty) {
                S.cov = hn::IfThenElse(miss, S.k + skip[h] - one, S.cov);
                S.k = hn::IfThenElse(miss, S.k + reach[h], hn::IfThenElse(back, S.cov + one, S.k));
                S.relax = hn::AndNot(back, hn::Or(S.relax, miss));
            } else {
                S.k = hn::IfThenElse(miss, S.k + skip[h], S.k);
            }
            const M beyond = hn::And(miss, S.k > zRes);
            S.active = hn::AndNot(beyond, S.active);
        }
    }
    for (size_t i = 0; i < known_.n; ++i) {
        const size_t r = size_t(known_.ray[i]);
        tHit[r] = pixel && known_.step[i] != 0 ? t0p[r] : known_.t[i];  // a cut: at t0 itself
        if (cut) cut[r] = known_.step[i] != 0;
    }
    if (found_.n) iterations += bisect<A, STREAMS, EYES>(df, c, level, p.postSteps, found_, rays, tHit);
    return iterations;
}

uint64_t MarchPacket(const PacketMarch& p, const RayBatch& rays) {
    return (withAlgebra)(p.algebra, [&](auto alg) {  // parenthesised: this target's types, not ADL's
        return rays.ox ? MarchPacketT<decltype(alg), true>(p, rays) : MarchPacketT<decltype(alg), false>(p, rays);
    });
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(MarchPacket);

uint64_t marchPacket(const PacketMarch& p, const RayBatch& rays) {
    return HWY_DYNAMIC_DISPATCH(MarchPacket)(p, rays);
}

}  // namespace j4d
#endif
