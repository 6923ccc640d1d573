// The lighting, occlusion and background kernels (render/light_simd.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/light_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <cmath>
#include <cstddef>

#include "render/light_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "render/lanes-inl.h"
#include "fractal/occlusion-inl.h"

/// storeLanes, with a whole vector stored directly.
template <class D>
HWY_INLINE void storeRow(D df, hn::Vec<D> v, float* dst, size_t base, size_t lanes) {
    if (lanes == hn::Lanes(df))
        hn::StoreU(v, df, dst + base);
    else
        storeLanes(df, v, dst, base, lanes);
}

/// Lanes [base, base + lanes) of the batch: every operation lane by lane, a multiply and an add
/// always apart (no MulAdd), in the order the scalar double code had them.
template <class D>
HWY_INLINE void lightLanes(D df, const LightLook& p, const LightBatch& b, size_t base, size_t lanes) {
    using V = hn::Vec<D>;
    const V zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    auto load = [&](const float* src) { return loadLanes(df, src, base, lanes); };
    const V nx = load(b.nx), ny = load(b.ny), nz = load(b.nz), nw = load(b.nw);
    const V bx = hn::Neg(load(b.dx)), by = hn::Neg(load(b.dy)), bz = hn::Neg(load(b.dz)), bw = hn::Neg(load(b.dw));
    const V occ = load(b.occlusion);
    V lit[3] = {zero, zero, zero}, shine[3] = {zero, zero, zero}, shadow = one;
    for (int l = 0; l < 2; ++l) {
        const LightLook::Light& L = p.light[l];
        if (!L.on) continue;
        const V lx = hn::Set(df, L.dir[0]), ly = hn::Set(df, L.dir[1]), lz = hn::Set(df, L.dir[2]),
                lw = hn::Set(df, L.dir[3]);
        const V d = (nx * lx + ny * ly) + (nz * lz + nw * lw);
        const V diffuse = hn::Max(zero, d);
        // reflected = 2 (n . L) n - L, against -dir.
        const V k = d + d;
        const V rx = k * nx - lx, ry = k * ny - ly, rz = k * nz - lz, rw = k * nw - lw;
        V x = hn::Max(zero, (rx * bx + ry * by) + (rz * bz + rw * bw));
        V power;
        if (p.wholeExponent) {
            power = one;
            for (unsigned e = p.wholeExponent; e; e >>= 1, x = x * x)
                if (e & 1) power = power * x;
        } else {
            alignas(64) float buf[64];
            hn::Store(x, df, buf);
            for (size_t i = 0; i < hn::Lanes(df); ++i) buf[i] = std::pow(buf[i], p.shininess);
            power = hn::Load(df, buf);
        }
        // Lights that cast no shadow take the occlusion instead (they light the creases too).
        const V v = L.shadowed ? load(b.vis[l]) : occ;
        const auto faces = diffuse > zero;
        const V spec = hn::IfThenElseZero(faces, power);
        const V intensity = hn::Set(df, L.intensity);
        const V kd = (intensity * diffuse) * v, ks = (intensity * spec) * v;
        for (int c = 0; c < 3; ++c) {
            const V color = hn::Set(df, L.color[c]);
            lit[c] = lit[c] + color * kd;
            shine[c] = shine[c] + color * ks;
        }
        if (l == 0) shadow = hn::IfThenElseZero(faces, load(b.vis[0]));
    }
    const V ambient = hn::Set(df, p.ambient), oneMinusAmbient = hn::Set(df, p.oneMinusAmbient);
    const V up = half + half * ny;  // world +y is the sky
    const V strength = hn::Set(df, p.specular);
    const V fog = p.fog ? load(b.fog) : zero;
    for (int c = 0; c < 3; ++c) {
        const V sky = hn::Set(df, p.sky[c]);
        V amb = p.hemisphere ? ambient * (hn::Set(df, p.ground[c]) * (one - up) + sky * up) : ambient * sky;
        if (p.ao) amb = amb * occ;
        const V albedo = load(b.albedo[c]);
        const V dif = albedo * (amb + oneMinusAmbient * lit[c]);
        const V specColor = hn::Set(df, p.specularColor[c]);
        const V highlight = strength * shine[c];
        const V sp = p.metallic ? (specColor * hn::Set(df, p.keep) + albedo * hn::Set(df, p.metal)) * highlight
                                : specColor * highlight;
        V col = dif + sp;
        if (p.exposure) col = col * hn::Set(df, p.exposureScale);
        if (p.filmic) {
            // Narkowicz's fit of the ACES filmic curve: a toe, a straight middle and a shoulder.
            const V x = hn::Max(zero, col);
            const V curve = (x * (hn::Set(df, 2.51f) * x + hn::Set(df, 0.03f))) /
                            (x * (hn::Set(df, 2.43f) * x + hn::Set(df, 0.59f)) + hn::Set(df, 0.14f));
            col = hn::Min(one, hn::Max(zero, curve));
        }
        // After the tone curve: a fully fogged surface shows the fog colour exactly.
        if (p.fog) col = col * (one - fog) + hn::Set(df, p.fogColor[c]) * fog;
        storeRow(df, dif, b.diffuse[c], base, lanes);
        storeRow(df, sp, b.specular[c], base, lanes);
        storeRow(df, col, b.color[c], base, lanes);
    }
    storeRow(df, shadow, b.shadow, base, lanes);
}

void LightSamples(const LightLook& look, const LightBatch& b) {
    const hn::ScalableTag<float> df;
    const size_t N = hn::Lanes(df);
    for (size_t i = 0; i < b.count; i += N) lightLanes(df, look, b, i, b.count - i < N ? b.count - i : N);
}

void OcclusionLanes(size_t count, int taps, const float* dist, float radius, float strength, float* occlusion) {
    const hn::ScalableTag<float> df;
    using V = hn::Vec<decltype(df)>;
    struct Ops {
        hn::ScalableTag<float> d;
        V set(float x) const { return hn::Set(d, x); }
        V min(V a, V b) const { return hn::Min(a, b); }
        V max(V a, V b) const { return hn::Max(a, b); }
    } op;
    const size_t N = hn::Lanes(df);
    for (size_t i = 0; i < count; i += N) {
        const size_t lanes = count - i < N ? count - i : N;
        const V occ = aoFactor<float, V>(op, taps, radius, strength,
                                         [&](int j) { return loadLanes(df, dist + size_t(j - 1) * count, i, lanes); });
        storeRow(df, occ, occlusion, i, lanes);
    }
}

void BackgroundLanes(const BackgroundLook& look, size_t count, const float* up, const float* forward, float* r,
                     float* g, float* b) {
    const hn::ScalableTag<float> df;
    using V = hn::Vec<decltype(df)>;
    const size_t N = hn::Lanes(df);
    const V zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    const V tanHalf = hn::Set(df, look.tanHalfFov);
    float* out[3] = {r, g, b};
    for (size_t i = 0; i < count; i += N) {
        const size_t lanes = count - i < N ? count - i : N;
        const V u = loadLanes(df, up, i, lanes), f = loadLanes(df, forward, i, lanes);
        // Rays that do not point forward (wide fields of view) take their up component alone.
        const V y = hn::IfThenElse(f > zero, u / (f * tanHalf), u);
        const V s = hn::Min(one, hn::Max(zero, half + half * y));
        for (int c = 0; c < 3; ++c)
            storeRow(df, hn::Set(df, look.bottom[c]) * (one - s) + hn::Set(df, look.top[c]) * s, out[c], i, lanes);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(LightSamples);
HWY_EXPORT(OcclusionLanes);
HWY_EXPORT(BackgroundLanes);

void lightSamples(const LightLook& look, const LightBatch& b) {
    HWY_DYNAMIC_DISPATCH(LightSamples)(look, b);
}

void occlusionLanes(size_t count, int taps, const float* dist, float radius, float strength, float* occlusion) {
    HWY_DYNAMIC_DISPATCH(OcclusionLanes)(count, taps, dist, radius, strength, occlusion);
}

void backgroundLanes(const BackgroundLook& look, size_t count, const float* up, const float* forward, float* r,
                     float* g, float* b) {
    HWY_DYNAMIC_DISPATCH(BackgroundLanes)(look, count, up, forward, r, g, b);
}

}  // namespace j4d
#endif
