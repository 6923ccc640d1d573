#pragma once
// Surface shading: normals (from the depth buffer, paper eqs. 7-9, or from the field's gradient)
// and the lighting model that turns a hit into a colour. Everything here is a function of the
// hit point, its normal and the ray, never of the thread or the tile, so frames stay
// bit-identical across thread counts.
//
// Units: directions are unit 4D world vectors; colours are linear RGB.

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "fractal/light_fit.h"
#include "render/camera.h"
#include "render/cuts.h"
#include "render/precision.h"
#include "render/shadow_lattice.h"
#include "render/tiles.h"
#include "scene/scene.h"

namespace j4d {

struct FieldPacket;  // render/field_simd.h

/// The shading kernels' (render/field_simd.h, shadow_simd.h) view of a set, without cut planes.
FieldPacket fieldPacket(const FractalParams& f);

/// Unit camera-space ray directions of one tile (at most SHADE_TILE a side) and a one-pixel
/// border around it, computed once: the depth-buffer normals look at each pixel's neighbours,
/// which would otherwise normalise every direction five times.
struct TileRays {
    static constexpr int SIDE = SHADE_TILE + 2;
    int x0 = 0, y0 = 0;
    Vec3 unit[SIDE * SIDE];

    TileRays(const Camera& cam, int tx0, int ty0, int tx1, int ty1);
    const Vec3& operator()(int x, int y) const { return unit[(y - y0) * SIDE + (x - x0)]; }
    /// Camera-space hit point of pixel (x, y) from its depth (t along the unit ray).
    Vec3 hitPoint(int x, int y, double t) const { return t * (*this)(x, y); }
};

/// Normal from the depth buffer, in camera space (right, up, forward), facing the camera.
Vec3 depthNormal(const Image& img, const Camera& cam, const TileRays& rays, int x, int y, Normals mode);

/// depthNormal(img, cam, rays, x, y, Normals::ZBuffer4) for x = x0 .. x1 - 1 of row y (at most
/// SHADE_TILE pixels, inside the tile of `rays`), bit for bit, in a loop the compiler vectorises.
/// Pixels that missed get a value that means nothing.
void depthNormalsRow(const Image& img, const Camera& cam, const TileRays& rays, int y, int x0, int x1, Vec3* out);

/// What the lighting model needs of one frame, computed once (unit light directions, ...).
struct ShadingContext {
    const Scene& scene;
    const Camera& cam;
    Vec4 light;            // unit direction toward the key light
    Vec4 fill;             // unit direction toward the fill light
    double boundRadius;    // a sphere about the origin holding the whole set (shadow rays end there)
    double tanSoft;        // soft shadows: tangent of the light's angular radius; 0 = hard
    double exposureScale;  // 2^exposure
    CutSet cuts;           // the cut planes: the removed side casts no shadow and occludes nothing
    HitPrecision precision;  // what the hits are known to within: shadow rays start past it
    LightFill lightFill;     // the set's light fit (fractal/light_fit.h): none for the default scene
    FractalParams shade;     // the set shadows, AO and gradient normals see (render/march.h: shadingFractal)
    DetailLevel detail;      // fractal.detail: pixel: the levels (shadeAtLevels)

    /// nearest: the frame's nearest hit (fractal.detail: pixel; render/march.h: shadingFractal).
    ShadingContext(const Scene& s, const Camera& c, double nearest = 0);
};

/// One surface sample to shade: where the ray hit and how the surface faces.
struct ShadeInput {
    Vec4 point;    // world hit point
    Vec4 normal;   // unit world normal, facing the ray's origin
    Vec4 dir;      // unit world ray direction
    double t = 0;  // distance from the eye along dir
    uint8_t cut = CUT_NONE;  // who cut the set open here (render/cuts.h): coloured, and lit, from the interior
};

/// Gradient normals for many samples at once: for every i with need[i] (every i when need is
/// null), in[i].normal = the gradient of the field's potential at in[i].point, by central
/// differences of half a pixel footprint at in[i].t along the camera's right, up and forward
/// axes, facing the ray's origin (-in[i].dir where the gradient vanishes). The six taps per
/// sample go through SIMD packets (render/field_simd.h); each normal depends on its own sample
/// only. Adds the iterations spent to `iters`.
void gradientNormals(const FractalParams& f, const Camera& cam, ShadeInput* in, size_t n, const uint8_t* need,
                     uint64_t& iters);

/// The surface colour at world point p (shading.coloring), one point at a time in double: the
/// reference surfaceColors is checked against. Adds the applications of f to `iters`.
Vec3 albedoAt(const Scene& scene, const Vec4& p, uint64_t& iters);

/// The image's right and up axes (world, unit): the directions a cut sample's relief is measured in.
struct ReliefAxes {
    Vec4 axis[2] = {Vec4(0), Vec4(0)};
};

/// How a cut sample's light sees the interior behind it (surfaceColors).
struct CutLook {
    Vec4 normal{0};  // the normal its light takes: -dir tilted by the interior's relief
    double cover = 1;  // the share of the ray the interior covers; the rest shows the background
};

/// albedoAt for n points at once, the orbits of potential and orbit_trap colouring in SIMD
/// packets (render/color_orbit_simd.h: colorOrbits), with the same bits. Adds each point's
/// applications of f to iters[i].
/// Cut samples (in[i].cut) are coloured from the interior behind them instead: taps along the
/// ray, front to back, each inside the set covering shading.interior.opacity of the rest (taps
/// in gaps none), through the fit's interior map. Where `look` is given, look[i] says how their
/// light sees it: the normal, -dir tilted by the slope of the interior's palette position across
/// `axes` (shading.interior.relief), and for the near clip (the eye inside) the share the
/// interior covers (a cut plane's face covers all). docs/flythrough.md.
void surfaceColors(const Scene& scene, const ShadeInput* in, size_t n, Vec3* out, uint64_t* iters,
                   const ReliefAxes& axes = {}, CutLook* look = nullptr);

/// The colour of a sample and the components it is made of (the compositing passes). The
/// passes are scene-referred (before exposure, tone curve and fog); the colour is display-
/// referred linear RGB, ready for the pixel filter and the sRGB encoding.
struct ShadeResult {
    Vec3 color{0};            // beauty, linear RGB
    Vec3 diffuse{0};          // albedo x (ambient + diffuse light), shadows and AO included
    Vec3 specular{0};         // highlight
    double shadow = 1;        // key light visibility: 1 lit, 0 in shadow or facing away
    double ao = 1;            // ambient occlusion factor: 1 open, 0 fully occluded
    double fog = 0;           // share of the fog colour in the beauty, 0..1
    uint64_t iterations = 0;  // applications of f spent shading (shadow rays, AO, colouring)
    uint32_t secondary = 0;   // shadow rays and occlusion taps traced for this sample
};

/// x^shininess for x in [0, 1], the highlight's falloff (paper section 5.2): by squaring for a
/// whole exponent up to 64 (within 1.5e-14 relative of std::pow), else std::pow.
double phongPower(double x, double shininess);

/// Shades one sample. Exactly shadeHits(ctx, &in, 1, &out).
ShadeResult shadeHit(const ShadingContext& ctx, const ShadeInput& in);

/// Shades n samples at once: their shadow rays and occlusion taps go through SIMD packets
/// together, which is several times faster than one at a time. Without `lattice`, out[i] depends
/// on in[i] only (bit for bit, whatever else is in the batch), so any grouping gives the same
/// frame. With it (the centres of one tile: render/shadow_lattice.h), the lattice points trace
/// first, and a sample between them that settleBetween settles takes its neighbours' mean
/// visibility instead of tracing: its result then depends on those neighbours too.
void shadeHits(const ShadingContext& ctx, const ShadeInput* in, size_t n, ShadeResult* out,
               const ShadowNeighbours* lattice = nullptr);

/// Gradient normals where `gradient` and need[i] (gradientNormals), then shadeHits. Under
/// fractal.detail: pixel the hits go in groups of one level each: a hit at t sees the fixed set
/// of m = floor(nu(t)) + 1 iterations, inside its own S(nu(t)) (render/detail_shading.cpp).
/// `lattice` (the centres of one tile) goes to shadeHits where the detail is fixed; under
/// fractal.detail: pixel every sample traces its own shadow rays.
void shadeAtLevels(const ShadingContext& ctx, const Camera& cam, ShadeInput* in, size_t n, const uint8_t* need,
                   bool gradient, ShadeResult* out, uint64_t& iters, const ShadowNeighbours* lattice = nullptr);

/// The compositing passes a ShadeResult carries besides the beauty colour, as EXR channel names
/// in the Nuke/Blender layer convention ("diffuse.R", "shadow.Y", ...), in a fixed order. The
/// renderer averages them per pixel like the colour (misses contribute zeros) and the EXR writer
/// stores them after R G B A Z N P. Whoever adds a pass adds its channels here and in
/// writeShadePasses, in the same order.
const std::vector<std::string>& shadePassChannels();

/// Writes r's passes into out[0 .. shadePassChannels().size()), in the order of the names.
void writeShadePasses(const ShadeResult& r, float* out);

/// The colour of a ray that misses the set: missColors of its components along the camera's up
/// and forward axes.
Vec3 missColor(const ShadingContext& ctx, const Vec4& dir);

/// The background of n missed rays at once, in float lanes (render/light_simd.h:
/// backgroundLanes), from their unit directions' components along the camera's up and forward
/// axes (camera space y and z): the colours into r, g, b. An even background (evenBackground)
/// is its top colour in float whatever the direction.
void missColors(const ShadingContext& ctx, size_t n, const float* up, const float* forward, float* r, float* g,
                float* b);

/// The same colours in double, for callers that keep them so (the refiner's samples): an even
/// background's top colour exactly, a gradient's float lanes widened.
void missColors(const ShadingContext& ctx, size_t n, const float* up, const float* forward, Vec3* out);

/// Whether every miss has the background's top colour (missColors then ignores the direction).
inline bool evenBackground(const ShadingParams& sh) {
    return sh.background.top == sh.background.bottom;
}

}  // namespace j4d
