// Lighting: Lambert plus Phong in 4D over the key and fill lights, shadow rays, ambient occlusion,
// exposure, the tone curve and fog; the shading passes and the background.
#include "render/shading.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/check.h"
#include "render/field_simd.h"
#include "render/light_simd.h"
#include "render/march.h"
#include "render/pixel_passes.h"
#include "render/precision.h"
#include "render/shadow_simd.h"

namespace j4d {

namespace {

/// The field with the frame's cut planes: the removed side holds nothing, so AO taps and
/// penumbrae measure their distance to what is kept (normals do not need them).
FieldPacket fieldPacket(const FractalParams& f, const CutSet& cuts) {
    FieldPacket fp = fieldPacket(f);
    fp.cutCount = cuts.count;
    fp.cutOverlap = cuts.overlap;
    for (int k = 0; k < cuts.count; ++k) {
        for (int c = 0; c < 4; ++c) fp.cutNormal[k][c] = float(cuts.planes[size_t(k)].normal[c]);
        fp.cutOffset[k] = float(cuts.planes[size_t(k)].offset);
    }
    return fp;
}

}  // namespace

ShadingContext::ShadingContext(const Scene& s, const Camera& c, double nearest)
    : scene(s),
      cam(c),
      light(glm::normalize(s.shading.light.direction)),
      fill(glm::normalize(s.shading.fill.direction)),
      boundRadius(boundingRadius(s.fractal)),
      tanSoft(s.shading.shadows == Shadows::Soft ? std::tan(s.shading.shadowSoftness * M_PI / 180) : 0.0),
      exposureScale(std::exp2(s.shading.exposure)),
      cuts(makeCutSet(s.cut)),
      precision(hitPrecision(s, c, makeMarchSetup(s))),
      lightFill(sceneLightFill(s)),
      shade(shadingFractal(s, 2.0 * c.tanHalfFov / c.height, nearest)),
      detail(frameDetail(s, c.eye, 2.0 * c.tanHalfFov / c.height)) {}

namespace {

constexpr int AO_TAPS = 4;        // distance taps along the normal
// Shadow rays start SHADOW_OFFSET t off the surface and step at least SHADOW_MIN_STEP t: angles,
// not pixel footprints, so a sample's shadow does not depend on the image's resolution (about
// 2 and 0.5 footprints of a 720p frame at a 40-degree field of view). Close up the start goes
// further where the hit's own error needs it (shadowOffset).
constexpr double SHADOW_OFFSET = 2e-3;
constexpr double SHADOW_MIN_STEP = 5e-4;

/// The least offset a shadow ray starts at: twice the most the hit lies from its crossing (the
/// march's depth bracket, render/precision.h) plus the float rounding of the hit and of the
/// shadow kernel's coordinates, so that no start lies inside the surface it leaves. Below
/// SHADOW_OFFSET t except in close-ups (docs/detail.md).
double shadowOffset(const ShadingContext& ctx, const ShadeInput& in) {
    return 2 * ctx.precision.hitBracket(in.t) + 0x1p-20 * (ctx.precision.eyeNorm + in.t);
}

/// Parameter where the ray o + t d (|d| = 1) leaves the sphere of radius R about the origin.
double sphereExit(const Vec4& o, const Vec4& d, double R) {
    double b = glm::dot(o, d), c = glm::dot(o, o) - R * R, disc = b * b - c;
    return disc > 0 ? std::max(0.0, -b + std::sqrt(disc)) : 0.0;
}

/// Structure-of-arrays scratch for one batch's packets: start(most) makes room for `most`
/// lanes (the arrays only grow, kept per thread), push() fills the next one.
struct Lanes {
    std::vector<float> x, y, z, w, a, b, c, out;
    std::vector<uint32_t> iters;
    std::vector<size_t> owner;
    size_t size = 0;
    void start(size_t most) {
        for (auto* v : {&x, &y, &z, &w, &a, &b, &c, &out})
            if (v->size() < most) v->resize(most);
        if (iters.size() < most) iters.resize(most);
        if (owner.size() < most) owner.resize(most);
        size = 0;
    }
    void push(const Vec4& p, size_t who) {
        x[size] = float(p.x), y[size] = float(p.y), z[size] = float(p.z), w[size] = float(p.w);
        owner[size++] = who;
    }
    /// A shadow ray's lane: its start, length, smallest step and penumbra bias.
    void pushRay(const Vec4& p, size_t who, double length, double minStep, double bias) {
        a[size] = float(length), b[size] = float(minStep), c[size] = float(bias);
        push(p, who);
    }
    void ready() {
        std::fill_n(out.begin(), size, 0.0f);
        std::fill_n(iters.begin(), size, 0u);
    }
};

}  // namespace

namespace {

/// The exponent phongPower takes by squaring: shininess where it is a whole number from 1 to 64
/// (the presets' 32 and 40), else 0 (std::pow).
unsigned wholeShininess(double shininess) {
    return shininess >= 1 && shininess <= 64 && shininess == std::floor(shininess) ? unsigned(shininess) : 0;
}

}  // namespace

double phongPower(double x, double shininess) {
    // A whole exponent by squaring: each squaring at most doubles the relative error, so within
    // 64 ulps (1.5e-14) of x^e, at a fraction of std::pow's cost (2.5% of a paper frame).
    if (unsigned e = wholeShininess(shininess)) {
        double result = 1, base = x;
        for (; e; e >>= 1, base *= base)
            if (e & 1) result *= base;
        return result;
    }
    return std::pow(x, shininess);
}

namespace {

/// Whether a light casts shadows (shadow rays are traced toward it); one that does not takes the
/// occlusion as its visibility.
bool castsShadows(const ShadingParams& sh, const LightParams& light) {
    return sh.shadows != Shadows::None && light.shadows == Toggle::On;
}

/// The float lighting kernel's view of a frame's look (render/light_simd.h), with the unit
/// directions toward the key light and the fill.
LightLook lightLook(const ShadingContext& ctx, const Vec4& key, const Vec4& fill) {
    const ShadingParams& sh = ctx.scene.shading;
    LightLook p;
    const LightParams* lights[2] = {&sh.light, &sh.fill};
    const Vec4* dirs[2] = {&key, &fill};
    for (int l = 0; l < 2; ++l) {
        LightLook::Light& L = p.light[l];
        L.on = lights[l]->intensity > 0;
        L.shadowed = castsShadows(sh, *lights[l]);
        for (int c = 0; c < 4; ++c) L.dir[c] = float((*dirs[l])[c]);
        for (int c = 0; c < 3; ++c) L.color[c] = float(lights[l]->color[c]);
        L.intensity = float(lights[l]->intensity);
    }
    p.ambient = float(sh.ambient), p.oneMinusAmbient = float(1.0 - sh.ambient);
    p.hemisphere = sh.sky != sh.ground;
    for (int c = 0; c < 3; ++c) {
        p.sky[c] = float(sh.sky[c]), p.ground[c] = float(sh.ground[c]);
        p.specularColor[c] = float(sh.specularColor[c]), p.fogColor[c] = float(sh.fog.color[c]);
    }
    p.ao = sh.ao > 0;
    p.specular = float(sh.specular);
    p.metallic = sh.metallic > 0, p.metal = float(sh.metallic), p.keep = float(1.0 - sh.metallic);
    p.exposure = sh.exposure != 0, p.exposureScale = float(ctx.exposureScale);
    p.filmic = sh.tone == Tone::Filmic;
    p.wholeExponent = wholeShininess(sh.shininess), p.shininess = float(sh.shininess);
    p.fog = sh.fog.density > 0;
    return p;
}

/// A light's direction for the view from inside the set (the eye inside: near-clip cut samples),
/// where the set hides every light: its direction across the image (L less its part along the
/// view axis F), raised toward the eye by INSIDE_RAISE, so the interior is lit from the light's
/// side of the image and from the front whatever side of the image plane the light is on (a
/// light straight along the view axis becomes a headlight, -F).
constexpr double INSIDE_RAISE = 0.7;
Vec4 insideLight(const Vec4& light, const Vec4& F) {
    return glm::normalize(light - (glm::dot(light, F) + INSIDE_RAISE) * F);
}

/// Samples lit a chunk at a time (stack arrays that stay in L1).
constexpr int LIGHT_CHUNK = 64;

/// Lambert plus Phong in 4D (paper section 5.2), summed over the lights, with a hemisphere
/// ambient, the occlusion, exposure, the tone curve and fog, for samples in[0 .. n) (n at most
/// LIGHT_CHUNK; their normals and directions in float rows nrm and dir, t in in), in float lanes
/// (render/light_simd.h: lightSamples): every field of out, the colours, diffuse and specular
/// parts, key-light visibility, occlusion, fog share, and the applications of f and secondary
/// rays spent (spent, traced). With the paper preset every extra factor is exactly 1 or 0.
void lightSurfaces(const LightLook& look, const FogParams& fogParams, int n, const float* const nrm[4],
                   const float* const dir[4], const ShadeInput* in, const Vec3* albedo, const double* vis0,
                   const double* vis1, const double* occlusion, const uint64_t* spent, const uint32_t* traced,
                   ShadeResult* out) {
    constexpr int N = LIGHT_CHUNK;
    // The chunk's albedos, visibilities and occlusion in float rows.
    float al[3][N], v0[N], v1[N], occ[N], fog[N];
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) al[k][i] = float(albedo[i][k]);
    for (int i = 0; i < n; ++i) v0[i] = float(vis0[i]), v1[i] = float(vis1[i]), occ[i] = float(occlusion[i]);
    for (int i = 0; i < n; ++i) out[i].fog = 0, fog[i] = 0;
    if (look.fog)
        for (int i = 0; i < n; ++i) {
            // The share of the fog colour, once a sample in double (std::exp).
            out[i].fog = 1.0 - std::exp(-fogParams.density * std::max(0.0, in[i].t - fogParams.start));
            fog[i] = float(out[i].fog);
        }
    float color[3][N], dif[3][N], sp[3][N], shadow[N];
    LightBatch b;
    b.count = size_t(n);
    b.nx = nrm[0], b.ny = nrm[1], b.nz = nrm[2], b.nw = nrm[3];
    b.dx = dir[0], b.dy = dir[1], b.dz = dir[2], b.dw = dir[3];
    b.vis[0] = v0, b.vis[1] = v1, b.occlusion = occ, b.fog = fog, b.shadow = shadow;
    for (int k = 0; k < 3; ++k)
        b.albedo[k] = al[k], b.color[k] = color[k], b.diffuse[k] = dif[k], b.specular[k] = sp[k];
    lightSamples(look, b);
    for (int i = 0; i < n; ++i) {
        ShadeResult& r = out[i];
        r.shadow = shadow[i];
        r.ao = occ[i];
        r.diffuse = {dif[0][i], dif[1][i], dif[2][i]};
        r.specular = {sp[0][i], sp[1][i], sp[2][i]};
        r.color = {color[0][i], color[1][i], color[2][i]};
        r.iterations = spent[i], r.secondary = traced[i];
    }
}

}  // namespace

void shadeHits(const ShadingContext& ctx, const ShadeInput* in, size_t n, ShadeResult* out,
               const ShadowNeighbours* lattice) {
    const ShadingParams& sh = ctx.scene.shading;
    const FieldPacket fp = fieldPacket(ctx.shade, ctx.cuts);
    struct LightUse {
        const LightParams& p;
        const Vec4& dir;
    };
    const LightUse lights[2] = {{sh.light, ctx.light}, {sh.fill, ctx.fill}};
    // Scratch kept per thread: a frame calls this once per tile and refinement batch.
    thread_local std::vector<double> visibility[2];
    thread_local std::vector<double> occlusion;
    thread_local Lanes lanes;
    // Whether a sample traced its own shadow rays toward the light at hand (the lattice's rule).
    thread_local std::vector<uint8_t> shadowTraced;
    // What each sample spends, added up in rows and written to its result once, with its colour.
    thread_local std::vector<uint64_t> spent;
    thread_local std::vector<uint32_t> traced;
    spent.assign(n, 0), traced.assign(n, 0);
    // The samples' points, normals and directions in float rows, for the AO taps and the lighting.
    thread_local std::vector<float> rows[12];
    for (auto& r : rows)
        if (r.size() < n) r.resize(n);
    float* const point[4] = {rows[0].data(), rows[1].data(), rows[2].data(), rows[3].data()};
    float* const normal[4] = {rows[4].data(), rows[5].data(), rows[6].data(), rows[7].data()};
    float* const direction[4] = {rows[8].data(), rows[9].data(), rows[10].data(), rows[11].data()};
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 4; ++c) normal[c][i] = float(in[i].normal[c]), direction[c][i] = float(in[i].dir[c]);
    if (sh.ao > 0)  // the points only for the AO taps
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) point[c][i] = float(in[i].point[c]);

    // Cast shadows: packets of rays per light, for the samples that face it; with a lattice, the
    // lattice first, then the samples between whose neighbours do not settle their visibility.
    const double footprint = 2.0 * ctx.cam.tanHalfFov / ctx.cam.height;
    for (int l = 0; l < 2; ++l) {
        const LightUse& L = lights[l];
        visibility[l].assign(n, 1.0);
        if (!castsShadows(sh, L.p) || !(L.p.intensity > 0)) continue;
        shadowTraced.assign(n, 0);
        auto casts = [&](size_t i) { return glm::dot(in[i].normal, L.dir) > 0 && in[i].cut == CUT_NONE; };
        auto pushSample = [&](size_t i) {
            if (!(glm::dot(in[i].normal, L.dir) > 0)) return;
            if (in[i].cut == CUT_NEAR) return;  // the eye inside the set: lit from the interior, no shadow ray
            shadowTraced[i] = 1;
            double off = std::max(SHADOW_OFFSET * in[i].t, shadowOffset(ctx, in[i]));
            Vec4 o = in[i].point + off * in[i].normal;
            double tEnd = sphereExit(o, L.dir, ctx.boundRadius);
            auto push = [&](const Vec4& start, double length, double bias) {
                lanes.pushRay(start, i, length, SHADOW_MIN_STEP * in[i].t, bias);
            };
            if (!ctx.cuts.count) {
                push(o, tEnd, off);
                return;
            }
            // Only the kept part of the set casts shadows: each kept stretch of the ray (two where
            // cut.remove: overlap skips the removed region) is its own lane, starting where it
            // begins (the penumbra's distance still counts from o); the sample takes the darker.
            KeptSpan spans[2];
            // No stretch (nothing kept on the way, or nothing to march): lit.
            const int count = tEnd > 0 ? ctx.cuts.keptSpans(o, L.dir, 0, tEnd, CUT_NEAR, spans) : 0;
            for (int j = 0; j < count; ++j) push(o + spans[j].t0 * L.dir, spans[j].t1 - spans[j].t0, off + spans[j].t0);
        };
        auto trace = [&]() {
            lanes.ready();
            const ShadowLight light{{float(L.dir.x), float(L.dir.y), float(L.dir.z), float(L.dir.w)},
                                    float(ctx.tanSoft), shadowSteps(fp.algebra), shadowSafety(fp.algebra),
                                    shadowRelax(fp.algebra)};
            shadowRays(fp, light,
                       ShadowBatch{lanes.size, lanes.x.data(), lanes.y.data(), lanes.z.data(), lanes.w.data(),
                                   lanes.a.data(), lanes.b.data(), lanes.c.data(), lanes.out.data(), lanes.iters.data()});
            for (size_t k = 0; k < lanes.size; ++k) {
                size_t i = lanes.owner[k];
                double v = lanes.out[k];
                if (sh.shadows == Shadows::Soft) v = v * v * (3 - 2 * v);  // smoothstep: a softer edge
                // A second lane of the same sample (a second kept stretch): the darker of the two.
                const bool again = k > 0 && lanes.owner[k - 1] == i;
                visibility[l][i] = again ? std::min(visibility[l][i], v) : v;
                spent[i] += lanes.iters[k];
                ++traced[i];
            }
        };
        lanes.start(2 * n);  // at most two kept stretches a sample
        for (size_t i = 0; i < n; ++i)
            if (!lattice || !lattice[i].count) pushSample(i);
        trace();
        if (!lattice) continue;
        lanes.start(2 * n);
        for (size_t i = 0; i < n; ++i) {
            const ShadowNeighbours& nb = lattice[i];
            if (!nb.count) continue;  // traced with the lattice
            if (!casts(i) ||
                !settleBetween(in, i, nb, visibility[l].data(), shadowTraced.data(), footprint, visibility[l][i]))
                pushSample(i);
        }
        trace();
    }

    // Ambient occlusion: how much of each tap's distance along the normal the set takes away.
    occlusion.assign(n, 1.0);
    if (sh.ao > 0) {
        // Tap-major lanes: tap j of sample i is lane (j - 1) n + i, so occlusionLanes reads each
        // tap's distances as one run.
        lanes.start(n * AO_TAPS);
        float* const tap[4] = {lanes.x.data(), lanes.y.data(), lanes.z.data(), lanes.w.data()};
        for (int j = 1; j <= AO_TAPS; ++j) {
            const float h = float(sh.aoRadius * j / AO_TAPS);  // in float: lane setup, not a hit
            for (int c = 0; c < 4; ++c) {
                float* t = tap[c] + size_t(j - 1) * n;
                for (size_t i = 0; i < n; ++i) t[i] = point[c][i] + h * normal[c][i];
            }
        }
        lanes.size = n * AO_TAPS;
        lanes.ready();
        fieldDistance(fp, lanes.size, lanes.x.data(), lanes.y.data(), lanes.z.data(), lanes.w.data(),
                      lanes.out.data(), lanes.iters.data());
        thread_local std::vector<float> occlusionF;
        occlusionF.resize(n);
        occlusionLanes(n, AO_TAPS, lanes.out.data(), float(sh.aoRadius), float(sh.ao), occlusionF.data());
        std::copy_n(occlusionF.begin(), n, occlusion.begin());
        for (size_t i = 0; i < n; ++i)
            if (in[i].cut == CUT_NEAR) occlusion[i] = 1.0;  // the eye inside the set: nothing occludes it
        for (int j = 0; j < AO_TAPS; ++j)
            for (size_t i = 0; i < n; ++i) spent[i] += lanes.iters[size_t(j) * n + i];
        for (size_t i = 0; i < n; ++i) traced[i] += AO_TAPS;
    }

    // The light a set of deep folds loses beyond the default scene's, given back (light_fit.h).
    if (!ctx.lightFill.none()) applyLightFill(ctx.lightFill, n, visibility[0].data(), visibility[1].data(), occlusion.data());

    thread_local std::vector<Vec3> albedos;
    thread_local std::vector<uint64_t> colorIters;
    albedos.resize(n);
    colorIters.assign(n, 0);
    // Cut samples are lit with their interior's relief (surfaceColors): those normals in the
    // lighting's rows, where there is one.
    thread_local std::vector<CutLook> cutLook;
    const bool anyCut = std::any_of(in, in + n, [](const ShadeInput& s) { return s.cut != CUT_NONE; });
    cutLook.resize(anyCut ? n : 0);
    for (size_t i = 0; i < cutLook.size(); ++i) cutLook[i] = {in[i].normal, 1.0};
    surfaceColors(ctx.scene, in, n, albedos.data(), colorIters.data(), ReliefAxes{{ctx.cam.right, ctx.cam.up}},
                  anyCut ? cutLook.data() : nullptr);
    for (size_t i = 0; i < n; ++i) spent[i] += colorIters[i];
    if (anyCut)
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) normal[c][i] = float(cutLook[i].normal[c]);

    // With the eye inside the set, the lights come from their side of the image, turned toward
    // the eye (insideLight), and what the interior leaves open shows the background.
    const bool palette = sh.coloring == Coloring::Potential || sh.coloring == Coloring::OrbitTrap;
    const LightLook look = lightLook(ctx, ctx.light, ctx.fill);
    const LightLook inside = anyCut && palette ? lightLook(ctx, insideLight(ctx.light, ctx.cam.forward),
                                                           insideLight(ctx.fill, ctx.cam.forward))
                                               : look;
    for (size_t i = 0; i < n;) {  // runs of samples with one look, a chunk at most
        const bool near = palette && in[i].cut == CUT_NEAR;
        size_t m = 1;
        while (m < size_t(LIGHT_CHUNK) && i + m < n && (palette && in[i + m].cut == CUT_NEAR) == near) ++m;
        const float* const nrm[4] = {normal[0] + i, normal[1] + i, normal[2] + i, normal[3] + i};
        const float* const dir[4] = {direction[0] + i, direction[1] + i, direction[2] + i, direction[3] + i};
        lightSurfaces(near ? inside : look, sh.fog, int(m), nrm, dir, in + i, albedos.data() + i,
                      visibility[0].data() + i, visibility[1].data() + i, occlusion.data() + i, spent.data() + i,
                      traced.data() + i, out + i);
        if (near)
            for (size_t k = i; k < i + m; ++k) {
                const double c = cutLook[k].cover;
                out[k].color = c * out[k].color + (1 - c) * missColor(ctx, in[k].dir);
                out[k].diffuse *= c, out[k].specular *= c;
            }
        i += m;
    }
}

ShadeResult shadeHit(const ShadingContext& ctx, const ShadeInput& in) {
    ShadeResult r;
    shadeHits(ctx, &in, 1, &r);
    return r;
}

const std::vector<std::string>& shadePassChannels() {
    static const std::vector<std::string> names = {"diffuse.R",  "diffuse.G", "diffuse.B", "specular.R", "specular.G",
                                                   "specular.B", "shadow.Y",  "ao.Y",      "fog.Y"};
    return names;
}

int shadePassCount(const Image& img) {
    const size_t n = shadePassChannels().size();
    return img.auxChannels() >= NP_CHANNELS + n ? int(n) : 0;
}

void writeShadePasses(const ShadeResult& r, float* out) {
    for (int c = 0; c < 3; ++c) out[c] = float(r.diffuse[c]);
    for (int c = 0; c < 3; ++c) out[3 + c] = float(r.specular[c]);
    out[6] = float(r.shadow);
    out[7] = float(r.ao);
    out[8] = float(r.fog);
}

void missColors(const ShadingContext& ctx, size_t n, const float* up, const float* forward, float* r, float* g,
                float* b) {
    // A vertical gradient in screen space: bottom at the image's lower edge, top at its upper.
    // An even one is its top colour wherever the ray goes.
    const BackgroundParams& bg = ctx.scene.shading.background;
    if (evenBackground(ctx.scene.shading)) {
        std::fill_n(r, n, float(bg.top.r)), std::fill_n(g, n, float(bg.top.g)), std::fill_n(b, n, float(bg.top.b));
        return;
    }
    BackgroundLook look;
    for (int c = 0; c < 3; ++c) look.top[c] = float(bg.top[c]), look.bottom[c] = float(bg.bottom[c]);
    look.tanHalfFov = float(ctx.cam.tanHalfFov);
    backgroundLanes(look, n, up, forward, r, g, b);
}

void missColors(const ShadingContext& ctx, size_t n, const float* up, const float* forward, Vec3* out) {
    if (evenBackground(ctx.scene.shading)) {  // the top colour itself, not its float
        std::fill_n(out, n, ctx.scene.shading.background.top);
        return;
    }
    constexpr size_t CHUNK = 64;  // the float lanes' colours on the stack
    for (size_t i = 0; i < n; i += CHUNK) {
        const size_t m = std::min(CHUNK, n - i);
        float r[CHUNK], g[CHUNK], b[CHUNK];
        missColors(ctx, m, up + i, forward + i, r, g, b);
        for (size_t k = 0; k < m; ++k) out[i + k] = Vec3(r[k], g[k], b[k]);
    }
}

Vec3 missColor(const ShadingContext& ctx, const Vec4& dir) {
    const float up = float(glm::dot(dir, ctx.cam.up)), forward = float(glm::dot(dir, ctx.cam.forward));
    Vec3 c;
    missColors(ctx, 1, &up, &forward, &c);
    return c;
}

}  // namespace j4d
