#pragma once
// The lighting of a batch of surface samples in float SIMD lanes (Highway's runtime dispatch, as
// the marcher): Lambert plus Phong in 4D over the key and fill lights, the hemisphere ambient
// with its occlusion, metallic highlights, exposure, the filmic curve and fog; the occlusion
// from the AO taps' distances; the background gradient of misses. Inputs and outputs are
// structure-of-arrays rows of float.
//
// Every lane depends on its own sample only and the kernels use +, -, *, /, min, max and compares
// (never a fused multiply-add, whose rounding differs between instruction sets), so the bits are
// the same on every target Highway has and whatever else shares a batch. std::pow (a shininess
// that is not a whole number up to 64) runs lane by lane in scalar code.

#include <cstddef>

namespace j4d {

/// What the lighting of a frame shares, in float, derived once from its shading parameters
/// (render/lighting.cpp: SurfaceLook).
struct LightLook {
    struct Light {
        bool on = false;        // intensity > 0
        bool shadowed = false;  // casts shadows: its visibility is vis[l]; else the occlusion
        float dir[4] = {0, 0, 0, 0};  // unit direction toward it
        float color[3] = {0, 0, 0};
        float intensity = 0;
    } light[2];                   // the key light and the fill
    float ambient = 0, oneMinusAmbient = 1;
    bool hemisphere = false;      // sky != ground: the ambient blends them by the normal's world y
    float sky[3] = {0, 0, 0}, ground[3] = {0, 0, 0};
    bool ao = false;              // the ambient takes the occlusion
    float specular = 0;           // the highlight's strength
    float specularColor[3] = {1, 1, 1};
    bool metallic = false;        // the highlight tinted by the albedo
    float metal = 0, keep = 1;    // metallic and 1 - metallic
    bool exposure = false;        // exposure != 0
    float exposureScale = 1;      // 2^exposure
    bool filmic = false;          // the tone curve (Narkowicz's ACES fit)
    unsigned wholeExponent = 0;   // x^shininess by squaring (1..64), or 0: std::pow
    float shininess = 32;
    bool fog = false;             // fog.density > 0: the colour blends toward fogColor by fog[i]
    float fogColor[3] = {0, 0, 0};
};

/// A batch of samples to light, structure of arrays of `count` entries each.
struct LightBatch {
    size_t count = 0;
    const float *nx = nullptr, *ny = nullptr, *nz = nullptr, *nw = nullptr;  // unit world normal
    const float *dx = nullptr, *dy = nullptr, *dz = nullptr, *dw = nullptr;  // unit ray direction
    const float* albedo[3] = {nullptr, nullptr, nullptr};
    const float* vis[2] = {nullptr, nullptr};  // the lights' visibility (shadow rays, the light fit)
    const float* occlusion = nullptr;          // 1 open .. 0 occluded
    const float* fog = nullptr;                // share of the fog colour (read where look.fog)
    float* color[3] = {nullptr, nullptr, nullptr};     // beauty: display-referred linear RGB
    float* diffuse[3] = {nullptr, nullptr, nullptr};   // albedo x (ambient + diffuse light)
    float* specular[3] = {nullptr, nullptr, nullptr};  // the highlight
    float* shadow = nullptr;                           // the key light's visibility where it faces it, else 0
};

/// Lights every sample of the batch (render/shading.h: ShadeResult says what each output is).
void lightSamples(const LightLook& look, const LightBatch& b);

/// The occlusion factor of `count` samples from their AO taps' distances to the set: tap j
/// (1..taps) at j / taps of `radius` along the normal, its distance for sample i at
/// dist[(j - 1) count + i]. Each tap counts the share of its height the set takes away, weighted
/// 1 / j, and `strength` scales the sum's share of the most it can be: 1 - strength min(1, s / S).
void occlusionLanes(size_t count, int taps, const float* dist, float radius, float strength, float* occlusion);

/// The background's vertical gradient: bottom at the image's lower edge, top at its upper.
struct BackgroundLook {
    float top[3] = {0, 0, 0}, bottom[3] = {0, 0, 0};
    float tanHalfFov = 1;
};

/// The background colour of `count` missed rays from their unit directions' components along
/// the camera's up and forward axes: the screen height y = up / (forward tanHalfFov) (up alone
/// for rays that do not point forward), mixing bottom and top by clamp(0.5 + 0.5 y, 0, 1).
void backgroundLanes(const BackgroundLook& look, size_t count, const float* up, const float* forward, float* r,
                     float* g, float* b);

}  // namespace j4d
