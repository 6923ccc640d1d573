// The fits' point queries in double lanes (fractal/fit_simd.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "fractal/fit_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "fractal/fit_simd.h"
#include "fractal/julia.h"  // DE_RADIUS2

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"

using DD = hn::ScalableTag<double>;
using V = hn::Vec<DD>;
using M = hn::Mask<DD>;

/// Points [i, i + lanes) of p; lanes past the end are 0.
HWY_INLINE Q4<V> loadPoints(DD d, const PointRows& p, size_t i, size_t lanes) {
    if (lanes == hn::Lanes(d))
        return {hn::LoadU(d, p.x.data() + i), hn::LoadU(d, p.y.data() + i), hn::LoadU(d, p.z.data() + i),
                hn::LoadU(d, p.w.data() + i)};
    alignas(64) double b[4][8] = {};
    for (size_t l = 0; l < lanes; ++l) b[0][l] = p.x[i + l], b[1][l] = p.y[i + l], b[2][l] = p.z[i + l], b[3][l] = p.w[i + l];
    return {hn::Load(d, b[0]), hn::Load(d, b[1]), hn::Load(d, b[2]), hn::Load(d, b[3])};
}

HWY_INLINE Q4<V> muOf(DD d, const FractalParams& f) {
    return {hn::Set(d, f.mu.x), hn::Set(d, f.mu.y), hn::Set(d, f.mu.z), hn::Set(d, f.mu.w)};
}

/// The lanes past `lanes`: done from the start.
HWY_INLINE M pastEnd(DD d, size_t lanes) {
    return hn::Not(hn::FirstN(d, lanes));
}

/// Which lanes of C packets q escape within n (escapeIteration, fractal/julia.h, not 0), `escaped`
/// the lanes taken as escaped already; escaped lanes iterate on until every lane has. One
/// packet's iterations are a chain of dependent operations, so C independent chains keep the FP
/// units busy (the lanes' arithmetic is unchanged).
template <class A, int C>
HWY_INLINE void escapesC(DD d, Q4<V>* q, const Q4<V>& mu, V b2, int n, M* escaped) {
    for (int k = 1; k <= n; ++k) {
        bool all = true;
        for (int c = 0; c < C; ++c) {
            q[c] = A::sqr(q[c]) + mu;
            escaped[c] = hn::Or(escaped[c], norm2(q[c]) > b2);
            all = all && hn::AllTrue(d, escaped[c]);
        }
        if (all) break;
    }
}

/// Byte l of INSIDE_BYTES[b] is 1 where bit l of b is 0: eight lanes' escape bits as their inside
/// flags, written with one store.
struct InsideBytes {
    uint64_t v[256];
    constexpr InsideBytes() : v() {
        for (int b = 0; b < 256; ++b)
            for (int l = 0; l < 8; ++l)
                if (!((b >> l) & 1)) v[b] |= uint64_t(1) << (8 * l);
    }
};
constexpr InsideBytes INSIDE_BYTES;

/// Stores the lanes of `escaped` below `lanes` as inside flags: 1 where not escaped. `inside`
/// has room for a whole packet's flags (eight bytes) whatever `lanes` is.
HWY_INLINE void storeInside(DD d, M escaped, uint8_t* inside, size_t lanes) {
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d, escaped, bits);  // at most 8 lanes of doubles: one byte
    const uint64_t flags = INSIDE_BYTES.v[bits[0]];
    if (lanes == 8) std::memcpy(inside, &flags, 8);
    else std::memcpy(inside, &flags, lanes);
}

constexpr int CHAINS = 2;  // packets in flight (ScanT, BisectT)

/// The scan's samples, every line's in turn, as one stream: each line's starting points are made
/// a packet at a time (the same operations as before, one line a packet) into a buffer, and the
/// buffer's points are iterated CHAINS packets at a time whatever lines they belong to, so no
/// packet idles past a line's last sample. A sample's membership goes to inside[its stream
/// index], which is l.first + s - 1 (the lines' samples are consecutive).
template <class A>
void ScanT(const FractalParams& f, const std::vector<LineScan>& lines, double step, uint8_t* inside) {
    const DD d;
    constexpr size_t MAXN = 8;  // doubles in the widest vector
    const size_t N = hn::Lanes(d), G = CHAINS * N;
    const Q4<V> mu = muOf(d, f);
    const V b2 = hn::Set(d, f.bailout * f.bailout), stepV = hn::Set(d, step);
    alignas(64) double iota[MAXN];
    for (size_t l = 0; l < MAXN; ++l) iota[l] = double(l);
    const V lane = hn::Load(d, iota);
    constexpr size_t CAP = 512;                            // points kept before they are iterated
    alignas(64) double px[CAP + MAXN], py[CAP + MAXN], pz[CAP + MAXN], pw[CAP + MAXN];
    uint8_t flags[CHAINS * MAXN + 8];
    size_t filled = 0, base = lines.empty() ? 0 : lines.front().first;  // base: the stream index of px[0]
    // Iterates the buffer's points [0, count) in groups of CHAINS packets; lanes past count idle.
    auto run = [&](size_t count) {
        for (size_t i0 = 0; i0 < count; i0 += G) {
            Q4<V> q[CHAINS];
            M esc[CHAINS];
            for (int c = 0; c < CHAINS; ++c) {
                const size_t i = i0 + size_t(c) * N;
                q[c] = {hn::Load(d, px + i), hn::Load(d, py + i), hn::Load(d, pz + i), hn::Load(d, pw + i)};
                esc[c] = pastEnd(d, i >= count ? 0 : std::min(count - i, N));
            }
            escapesC<A, CHAINS>(d, q, mu, b2, f.maxIterations, esc);
            for (int c = 0; c < CHAINS; ++c) storeInside(d, esc[c], flags + size_t(c) * N, N);
            std::memcpy(inside + base + i0, flags, std::min(G, count - i0));
        }
    };
    for (const LineScan& l : lines) {
        const V h = hn::Set(d, l.h);
        const Q4<V> o{hn::Set(d, l.o.x), hn::Set(d, l.o.y), hn::Set(d, l.o.z), hn::Set(d, l.o.w)},
            dir{hn::Set(d, l.d.x), hn::Set(d, l.d.y), hn::Set(d, l.d.z), hn::Set(d, l.d.w)};
        for (int s = 1; s <= l.samples; s += int(N)) {
            const V a = h - (hn::Set(d, double(s)) + lane) * stepV;  // l.h - s step, s exact
            hn::StoreU(o.r + a * dir.r, d, px + filled);  // lanes past the line's end are
            hn::StoreU(o.i + a * dir.i, d, py + filled);  // overwritten by the next line's
            hn::StoreU(o.j + a * dir.j, d, pz + filled);
            hn::StoreU(o.k + a * dir.k, d, pw + filled);
            filled += std::min(size_t(l.samples - s + 1), N);
            if (filled + N > CAP) {  // iterate the whole groups; the rest moves to the front
                const size_t done = filled / G * G;
                run(done);
                for (size_t k = done; k < filled; ++k)
                    px[k - done] = px[k], py[k - done] = py[k], pz[k - done] = pz[k], pw[k - done] = pw[k];
                filled -= done, base += done;
            }
        }
    }
    for (size_t k = filled; k < (filled + G - 1) / G * G; ++k) px[k] = py[k] = pz[k] = pw[k] = 0;  // idle lanes
    run(filled);
}

template <class A>
void BisectT(const FractalParams& f, Bisections& b, int rounds) {
    const DD d;
    const size_t N = hn::Lanes(d);
    const Q4<V> mu = muOf(d, f);
    const V b2 = hn::Set(d, f.bailout * f.bailout), half = hn::Set(d, 0.5);
    alignas(64) double buf[10][8];
    double* rows[10] = {b.ox.data(), b.oy.data(), b.oz.data(), b.ow.data(), b.dx.data(),
                        b.dy.data(), b.dz.data(), b.dw.data(), b.out.data(), b.in.data()};
    for (size_t i0 = 0; i0 < b.size(); i0 += CHAINS * N) {
        Q4<V> o[CHAINS], dir[CHAINS];
        V out[CHAINS], in[CHAINS];
        M past[CHAINS];
        for (int c = 0; c < CHAINS; ++c) {
            const size_t i = i0 + size_t(c) * N, lanes = i >= b.size() ? 0 : std::min(b.size() - i, N);
            V v[10];
            for (int r = 0; r < 10; ++r) {
                if (lanes == N) {
                    v[r] = hn::LoadU(d, rows[r] + i);
                    continue;
                }
                for (size_t l = 0; l < N; ++l) buf[r][l] = l < lanes ? rows[r][i + l] : 0.0;
                v[r] = hn::Load(d, buf[r]);
            }
            o[c] = {v[0], v[1], v[2], v[3]}, dir[c] = {v[4], v[5], v[6], v[7]};
            out[c] = v[8], in[c] = v[9];
            past[c] = pastEnd(d, lanes);
        }
        for (int k = 0; k < rounds; ++k) {
            Q4<V> q[CHAINS];
            M esc[CHAINS];
            V mid[CHAINS];
            for (int c = 0; c < CHAINS; ++c) {
                mid[c] = half * (out[c] + in[c]);
                q[c] = {o[c].r + mid[c] * dir[c].r, o[c].i + mid[c] * dir[c].i, o[c].j + mid[c] * dir[c].j,
                        o[c].k + mid[c] * dir[c].k};
                esc[c] = past[c];
            }
            escapesC<A, CHAINS>(d, q, mu, b2, f.maxIterations, esc);
            for (int c = 0; c < CHAINS; ++c) {
                out[c] = hn::IfThenElse(esc[c], mid[c], out[c]);
                in[c] = hn::IfThenElse(esc[c], in[c], mid[c]);
            }
        }
        for (int c = 0; c < CHAINS; ++c) {
            const size_t i = i0 + size_t(c) * N, lanes = i >= b.size() ? 0 : std::min(b.size() - i, N);
            if (lanes == N) {
                hn::StoreU(out[c], d, b.out.data() + i);
                hn::StoreU(in[c], d, b.in.data() + i);
                continue;
            }
            hn::Store(out[c], d, buf[8]);
            hn::Store(in[c], d, buf[9]);
            for (size_t l = 0; l < lanes; ++l) b.out[i + l] = buf[8][l], b.in[i + l] = buf[9][l];
        }
    }
}

/// escapeIteration (fractal/julia.h) == 0.
template <class A>
void InsideT(const FractalParams& f, const PointRows& p, uint8_t* inside) {
    const DD d;
    const size_t N = hn::Lanes(d);
    const Q4<V> mu = muOf(d, f);
    const V b2 = hn::Set(d, f.bailout * f.bailout);
    for (size_t i = 0; i < p.size(); i += N) {
        const size_t lanes = p.size() - i < N ? p.size() - i : N;
        Q4<V> q = loadPoints(d, p, i, lanes);
        M escaped = pastEnd(d, lanes);
        escapesC<A, 1>(d, &q, mu, b2, f.maxIterations, &escaped);
        storeInside(d, escaped, inside + i, lanes);
    }
}

/// distanceEstimate<A, DEForm::Level> (fractal/julia.h): a lane's dr and r2 stop where its
/// scalar loop breaks; r ln(r / bailout) / (2 dr) lane by lane.
template <class A>
void DistanceT(const FractalParams& f, const PointRows& p, double* dist) {
    const DD d;
    const size_t N = hn::Lanes(d);
    const Q4<V> mu = muOf(d, f);
    const V b2 = hn::Set(d, f.bailout * f.bailout), far2 = hn::Set(d, DE_RADIUS2),
            twoC = hn::Set(d, 2 * A::NORM_MUL_BOUND), one = hn::Set(d, 1.0);
    alignas(64) double dr8[8], r28[8], esc8[8];
    for (size_t i = 0; i < p.size(); i += N) {
        const size_t lanes = p.size() - i < N ? p.size() - i : N;
        Q4<V> q = loadPoints(d, p, i, lanes);
        V dr = one, r2 = norm2(q);
        M done = pastEnd(d, lanes), escaped = hn::FirstN(d, 0);
        for (int k = 1; k <= f.maxIterations; ++k) {
            const V ndr = dr * (twoC * hn::Sqrt(r2));
            q = A::sqr(q) + mu;
            const V nr2 = norm2(q);
            dr = hn::IfThenElse(done, dr, ndr);
            r2 = hn::IfThenElse(done, r2, nr2);
            escaped = hn::Or(escaped, hn::AndNot(done, nr2 > b2));
            done = hn::Or(done, hn::And(escaped, r2 > far2));
            if (hn::AllTrue(d, done)) break;
        }
        hn::Store(dr, d, dr8);
        hn::Store(r2, d, r28);
        hn::Store(hn::IfThenElseZero(escaped, one), d, esc8);
        for (size_t l = 0; l < lanes; ++l) {
            if (esc8[l] == 0) {
                dist[i + l] = 0;
                continue;
            }
            const double r = std::sqrt(r28[l]);
            dist[i + l] = r * std::log(r / f.bailout) / (2.0 * dr8[l]);
        }
    }
}

/// potential<A> (fractal/julia.h): a lane keeps its |q|^2 and the iteration where it passed
/// 1e100; the logarithm and the rescaling lane by lane (potentialAt).
template <class A>
void PotentialT(const FractalParams& f, const PointRows& p, double* value, uint64_t* iterations) {
    const DD d;
    const size_t N = hn::Lanes(d);
    const Q4<V> mu = muOf(d, f);
    const V huge = hn::Set(d, POTENTIAL_STOP_R2), zero = hn::Zero(d);
    alignas(64) double r28[8], at8[8];
    for (size_t i = 0; i < p.size(); i += N) {
        const size_t lanes = p.size() - i < N ? p.size() - i : N;
        Q4<V> q = loadPoints(d, p, i, lanes);
        V r2 = norm2(q), at = zero;  // at: the iteration that passed 1e100, 0 for none
        M done = pastEnd(d, lanes);
        for (int k = 1; k <= f.maxIterations; ++k) {
            q = A::sqr(q) + mu;
            const V nr2 = norm2(q);
            r2 = hn::IfThenElse(done, r2, nr2);
            const M passed = hn::AndNot(done, nr2 > huge);
            at = hn::IfThenElse(passed, hn::Set(d, double(k)), at);
            done = hn::Or(done, passed);
            if (hn::AllTrue(d, done)) break;
        }
        hn::Store(r2, d, r28);
        hn::Store(at, d, at8);
        uint64_t spent = 0;
        for (size_t l = 0; l < lanes; ++l) {
            const int k = at8[l] > 0 ? int(at8[l]) : f.maxIterations;
            value[i + l] = potentialAt(r28[l], k, f.maxIterations);
            spent += uint64_t(k);
        }
        if (iterations) *iterations += spent;
    }
}

void ScanLanes(const FractalParams& f, const std::vector<LineScan>& lines, double step, uint8_t* inside) {
    HWY_NAMESPACE::withAlgebra(f.algebra, [&](auto alg) { ScanT<decltype(alg)>(f, lines, step, inside); });
}
void BisectLanes(const FractalParams& f, Bisections& b, int rounds) {
    HWY_NAMESPACE::withAlgebra(f.algebra, [&](auto alg) { BisectT<decltype(alg)>(f, b, rounds); });
}
void InsideLanes(const FractalParams& f, const PointRows& p, uint8_t* inside) {
    HWY_NAMESPACE::withAlgebra(f.algebra, [&](auto alg) { InsideT<decltype(alg)>(f, p, inside); });
}
void DistanceLanes(const FractalParams& f, const PointRows& p, double* dist) {
    HWY_NAMESPACE::withAlgebra(f.algebra, [&](auto alg) { DistanceT<decltype(alg)>(f, p, dist); });
}
void PotentialLanes(const FractalParams& f, const PointRows& p, double* value, uint64_t* iterations) {
    HWY_NAMESPACE::withAlgebra(f.algebra, [&](auto alg) { PotentialT<decltype(alg)>(f, p, value, iterations); });
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(ScanLanes);
HWY_EXPORT(BisectLanes);
HWY_EXPORT(InsideLanes);
HWY_EXPORT(DistanceLanes);
HWY_EXPORT(PotentialLanes);

void scanLanes(const FractalParams& f, const std::vector<LineScan>& lines, double step, uint8_t* inside) {
    HWY_DYNAMIC_DISPATCH(ScanLanes)(f, lines, step, inside);
}
void bisectLanes(const FractalParams& f, Bisections& b, int rounds) {
    HWY_DYNAMIC_DISPATCH(BisectLanes)(f, b, rounds);
}
void insideLanes(const FractalParams& f, const PointRows& p, uint8_t* inside) {
    HWY_DYNAMIC_DISPATCH(InsideLanes)(f, p, inside);
}
void distanceLanes(const FractalParams& f, const PointRows& p, double* dist) {
    HWY_DYNAMIC_DISPATCH(DistanceLanes)(f, p, dist);
}
void potentialLanes(const FractalParams& f, const PointRows& p, double* value, uint64_t* iterations) {
    HWY_DYNAMIC_DISPATCH(PotentialLanes)(f, p, value, iterations);
}

}  // namespace j4d
#endif
