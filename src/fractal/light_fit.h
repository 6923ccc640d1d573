#pragma once
// The light fitted to the set (with shading.palette.fit: scene): a set of thin, deep folds (mu =
// (-1, 0.2) at n = 20, a stack of sheets) shades its own folds, so shadow rays and occlusion
// take far more of its light than they take of the default scene's, and the studio look turned
// dark where the palette alone would not (issue 31). Shadow rays and occlusion treat the set as
// black, yet thin bright folds light each other (the bounce light they leave out); the fit gives
// back to such a set half the light it loses beyond what the default scene loses.
//
// Like the palette fit it is a function of the set and the lighting only, measured once per set
// at the palette fit's boundary points (fractal/palette_fit.h: boundaryPoints), never of the
// camera or the frame: a still, a flythrough's frames and every shard get the same.

#include <memory>

#include "fractal/palette_fit.h"  // FitPath
#include "scene/scene.h"

namespace j4d {

/// How much of the light the occlusion terms take a sample is given back: visibility v becomes
/// v + share (1 - v). 0 and 0 for the default scene (and for any set that keeps as much light).
struct LightFill {
    double shadow = 0;     // for the shadow rays' visibility (both lights)
    double occlusion = 0;  // for the ambient occlusion factor
    bool none() const { return shadow == 0 && occlusion == 0; }
};

/// What a set keeps of its light at its boundary points, under a scene's lighting.
struct LightKept {
    double key = 1;        // the key light's mean visibility, weighted by the Lambert term n.L
    double occlusion = 1;  // the mean ambient occlusion factor
};

/// Measures LightKept at the boundary points of the set `f` under the lighting of `sh` (the key
/// light's direction, shading.shadows and shadow_softness, ao and ao_radius), in double
/// arithmetic in a fixed order (deterministic; `path` gives the same bits either way): gradient
/// normals of the field, a shadow ray sphere-traced toward the key light, the four occlusion taps
/// along the normal.
LightKept measureLight(const FractalParams& f, const ShadingParams& sh, FitPath path = FitPath::Lanes);

/// The fill that gives back half of what `set` loses beyond `reference` (one bounce off folds
/// of albedo about 0.5): per term, 0.5 (reference - set) / (1 - set) where the set keeps less,
/// else 0; the set's mean visibility after the fill is halfway to the reference's.
LightFill lightFill(const LightKept& set, const LightKept& reference);

/// The scene's fill against the default scene's set (mu = -0.2 + 0.8i, n = 8, quaternions,
/// bailout 4) under the scene's own lighting, through a process-wide cache (thread-safe). None
/// where the scene's palette is not fitted (shading.palette.fit: none, or a colouring other
/// than potential and orbit_trap), where nothing occludes (no shadows and no AO) and for the
/// default set itself, so its frames are bit-identical to before.
LightFill sceneLightFill(const Scene& scene);

/// Applies the fill to n samples' key and fill visibility and occlusion factors.
inline void applyLightFill(const LightFill& fill, size_t n, double* vis0, double* vis1, double* occlusion) {
    for (size_t i = 0; i < n; ++i) {
        vis0[i] += fill.shadow * (1 - vis0[i]);
        vis1[i] += fill.shadow * (1 - vis1[i]);
        occlusion[i] += fill.occlusion * (1 - occlusion[i]);
    }
}

}  // namespace j4d
