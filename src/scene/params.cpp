#include "scene/params.h"

#include <limits>

#include "core/check.h"
#include "scene/param_fields.h"

namespace j4d {

namespace detail {

namespace {

bool kindMatches(const Entry& e) {
    const int width = numericWidth(e.info.kind);
    const size_t choices = e.info.choices.size();
    return e.ref.index() == size_t(e.info.kind) &&
           (e.info.kind == ParamKind::Enum ? choices > 0 : width < 2 || choices == size_t(width));
}

/// A field whose type does not fit its kind, a vector without component names or a colour without
/// its range is a bug in the table below.
std::vector<Entry> checked(std::vector<Entry> table) {
    for (const auto& e : table) {
        if (!kindMatches(e))
            detail::checkFailed("the field's type matches its ParamKind", e.info.path, SourceLocation::current());
        if (e.info.kind == ParamKind::Vector3 && !e.info.range)
            detail::checkFailed("a colour key has a range", e.info.path, SourceLocation::current());
    }
    return table;
}

constexpr double INF = std::numeric_limits<double>::infinity();
constexpr ParamRange COORDINATE{-MAX_COORDINATE, MAX_COORDINATE};
constexpr ParamRange POSITIVE{0, INF, true, false};
constexpr ParamRange NOT_NEGATIVE{0, INF};
constexpr ParamRange COLOUR{0, INF, false, false, "{} is negative; colours are linear RGB, 0 or more"};

}  // namespace

#define J4D_FIELD(expr) makeField([](Scene & s) -> auto& { return s.expr; })

const std::vector<Entry>& paramEntries() {
    static const std::vector<Entry> table = checked({
        {{"fractal.algebra", ParamKind::Enum, ALGEBRA_NAMES,
          "multiplication rules of f(q) = q^2 + mu (paper eqs. 3, 13, 14, 15)"},
         J4D_FIELD(fractal.algebra)},
        {{"fractal.mu", ParamKind::Vector4, RIJK, "the constant mu, components (1, i, j, k)", COORDINATE},
         J4D_FIELD(fractal.mu)},
        {{"fractal.max_iterations",
          ParamKind::Integer,
          {},
          "n: iterations before a point counts as inside",
          ParamRange{1, 100000}},
         J4D_FIELD(fractal.maxIterations)},
        {{"fractal.bailout",
          ParamKind::Number,
          {},
          "a point escapes once the norm of q_k exceeds it",
          ParamRange{0, MAX_BAILOUT, true}},
         J4D_FIELD(fractal.bailout)},
        {{"camera.position", ParamKind::Vector4, XYZW, "eye point (x, y, z, w)", COORDINATE},
         J4D_FIELD(camera.position)},
        {{"camera.target", ParamKind::Vector4, XYZW, "point looked at", COORDINATE}, J4D_FIELD(camera.target)},
        {{"camera.up", ParamKind::Vector4, XYZW, "image up direction"}, J4D_FIELD(camera.up)},
        {{"camera.limbo", ParamKind::Vector4, XYZW, "the image space is perpendicular to it"}, J4D_FIELD(camera.limbo)},
        {{"camera.fov",
          ParamKind::Number,
          {},
          "vertical field of view, degrees",
          ParamRange{0, 180, true, true, "must be between 0 and 180 degrees (exclusive)"}},
         J4D_FIELD(camera.fov)},
        {{"camera.rotate.xy", ParamKind::Number, {}, "turn the camera about the target in the x-y plane, degrees"},
         J4D_FIELD(camera.rotate.xy)},
        {{"camera.rotate.xz", ParamKind::Number, {}, "same, x-z plane"}, J4D_FIELD(camera.rotate.xz)},
        {{"camera.rotate.xw", ParamKind::Number, {}, "same, x-w plane"}, J4D_FIELD(camera.rotate.xw)},
        {{"camera.rotate.yz", ParamKind::Number, {}, "same, y-z plane"}, J4D_FIELD(camera.rotate.yz)},
        {{"camera.rotate.yw", ParamKind::Number, {}, "same, y-w plane"}, J4D_FIELD(camera.rotate.yw)},
        {{"camera.rotate.zw", ParamKind::Number, {}, "same, z-w plane"}, J4D_FIELD(camera.rotate.zw)},
        {{"camera.shutter",
          ParamKind::Number,
          {},
          "motion blur: fraction of the frame interval the shutter is open, 0..1 (0 = off, 0.5 = 180 degrees)",
          ParamRange{0, 1}},
         J4D_FIELD(camera.shutter)},
        {{"camera.shutter_position", ParamKind::Enum, SHUTTER_POSITION_NAMES,
          "where the open shutter lies: centred on the frame's time, opening or closing at it"},
         J4D_FIELD(camera.shutterPosition)},
        {{"camera.aperture",
          ParamKind::Number,
          {},
          "depth of field: lens radius, scene units (0 = pinhole)",
          ParamRange{0, MAX_COORDINATE}},
         J4D_FIELD(camera.aperture)},
        {{"camera.focus_distance",
          ParamKind::NumberOrAuto,
          {},
          "distance in focus along the view direction, or auto (the target's distance)",
          POSITIVE},
         J4D_FIELD(camera.focusDistance)},
        {{"camera.focus_pixel", ParamKind::Vector2, XY,
          "focus on this pixel's centre hit, each frame (negative = off: focus_distance)"},
         J4D_FIELD(camera.focusPixel)},
        {{"camera.bokeh_blades", ParamKind::Integer, {}, "sides of the aperture polygon (0 = round, else 3..16)"},
         J4D_FIELD(camera.bokehBlades)},
        {{"camera.bokeh_rotation",
          ParamKind::Number,
          {},
          "turn of the aperture polygon, degrees",
          ParamRange{-1e6, 1e6}},
         J4D_FIELD(camera.bokehRotation)},
        {{"camera.path.look_ahead",
          ParamKind::Number,
          {},
          "flight paths: the target is the camera.position track this many seconds later (0 = off: camera.target)",
          ParamRange{0, 3600}},
         J4D_FIELD(camera.path.lookAhead)},
        {{"camera.path.bank",
          ParamKind::Number,
          {},
          "flight paths: roll into turns by atan(bank x the path's sideways acceleration); 0 = none (camera.up)",
          ParamRange{-100, 100}},
         J4D_FIELD(camera.path.bank)},
        {{"march.method", ParamKind::Enum, METHOD_NAMES, "how rays find the surface"}, J4D_FIELD(march.method)},
        {{"march.z_resolution", ParamKind::Integer, {}, "samples between near and far", ParamRange{1, 10000000}},
         J4D_FIELD(march.zResolution)},
        {{"march.post_steps",
          ParamKind::Integer,
          {},
          "bisection steps after the first inside sample",
          ParamRange{0, 60}},
         J4D_FIELD(march.postSteps)},
        {{"march.near", ParamKind::NumberOrAuto, {}, "start of the scan along each ray, or auto", NOT_NEGATIVE},
         J4D_FIELD(march.nearPlane)},
        {{"march.far", ParamKind::NumberOrAuto, {}, "end of the scan along each ray, or auto", POSITIVE},
         J4D_FIELD(march.farPlane)},
        {{"march.de_safety",
          ParamKind::Number,
          {},
          "fraction of the distance estimate taken per step",
          ParamRange{0, 1, true, false, "must be in (0, 1]"}},
         J4D_FIELD(march.deSafety)},
        {{"march.de_max_steps",
          ParamKind::Integer,
          {},
          "de: estimates per ray before giving up",
          ParamRange{1, 1000000}},
         J4D_FIELD(march.deMaxSteps)},
        {{"march.de_epsilon",
          ParamKind::Number,
          {},
          "de: hit when the estimate is below this many pixel footprints",
          POSITIVE},
         J4D_FIELD(march.deEpsilon)},
        {{"cut.plane1.normal", ParamKind::Vector4, XYZW,
          "cut plane 1: 4D normal toward the side it removes (any length; all zero = off)", COORDINATE},
         J4D_FIELD(cut.planes[0].normal)},
        {{"cut.plane1.offset",
          ParamKind::Number,
          {},
          "cut plane 1: keeps the points p with dot(n, p) <= offset, n the unit normal (scene units)",
          COORDINATE},
         J4D_FIELD(cut.planes[0].offset)},
        {{"cut.plane2.normal", ParamKind::Vector4, XYZW, "cut plane 2: normal (see cut.plane1.normal)", COORDINATE},
         J4D_FIELD(cut.planes[1].normal)},
        {{"cut.plane2.offset", ParamKind::Number, {}, "cut plane 2: offset (see cut.plane1.offset)", COORDINATE},
         J4D_FIELD(cut.planes[1].offset)},
        {{"cut.plane3.normal", ParamKind::Vector4, XYZW, "cut plane 3: normal (see cut.plane1.normal)", COORDINATE},
         J4D_FIELD(cut.planes[2].normal)},
        {{"cut.plane3.offset", ParamKind::Number, {}, "cut plane 3: offset (see cut.plane1.offset)", COORDINATE},
         J4D_FIELD(cut.planes[2].offset)},
        {{"cut.remove", ParamKind::Enum, CUT_REMOVE_NAMES,
          "each: every plane removes its side; overlap: only where all their removed sides overlap"},
         J4D_FIELD(cut.remove)},
        {{"shading.preset", ParamKind::Enum, PRESET_NAMES,
          "studio (shadows, AO, gradient background, filmic) or paper (section 5.2); keys set next to it override it"},
         J4D_FIELD(shading.preset)},
        {{"shading.normals", ParamKind::Enum, NORMALS_NAMES, "how surface normals are estimated"},
         J4D_FIELD(shading.normals)},
        {{"shading.color", ParamKind::Vector3, RGB, "surface colour (flat colouring), linear RGB", COLOUR},
         J4D_FIELD(shading.color)},
        {{"shading.coloring", ParamKind::Enum, COLORING_NAMES,
          "surface colour: flat, or the palette over the potential, an orbit trap or the hit's w"},
         J4D_FIELD(shading.coloring)},
        {{"shading.palette.low", ParamKind::Vector3, RGB, "palette stop at 0, linear RGB", COLOUR},
         J4D_FIELD(shading.palette.low)},
        {{"shading.palette.mid", ParamKind::Vector3, RGB, "palette stop at 0.5", COLOUR},
         J4D_FIELD(shading.palette.mid)},
        {{"shading.palette.high", ParamKind::Vector3, RGB, "palette stop at 1", COLOUR},
         J4D_FIELD(shading.palette.high)},
        {{"shading.palette.offset", ParamKind::Number, {}, "palette position = offset + scale * value"},
         J4D_FIELD(shading.palette.offset)},
        {{"shading.palette.scale", ParamKind::Number, {}, "see palette.offset"}, J4D_FIELD(shading.palette.scale)},
        {{"shading.palette.fit", ParamKind::Enum, PALETTE_FIT_NAMES,
          "scene: potential and orbit-trap values mapped through the set's own distribution first, and a set of deep folds given back half the light its shadows and AO take beyond the default set's (none: as they are)"},
         J4D_FIELD(shading.palette.fit)},
        {{"shading.trap", ParamKind::Vector4, XYZW, "orbit_trap: 4D point the orbit's closest approach is measured to"},
         J4D_FIELD(shading.trap)},
        {{"shading.background.top", ParamKind::Vector3, RGB, "colour where rays miss, top of the image, linear RGB",
          COLOUR},
         J4D_FIELD(shading.background.top)},
        {{"shading.background.bottom", ParamKind::Vector3, RGB, "the same at the bottom (vertical gradient)", COLOUR},
         J4D_FIELD(shading.background.bottom)},
        {{"shading.light", ParamKind::Vector4, XYZW, "4D world direction toward the key light"},
         J4D_FIELD(shading.light.direction)},
        {{"shading.light_color", ParamKind::Vector3, RGB, "key light colour, linear RGB", COLOUR},
         J4D_FIELD(shading.light.color)},
        {{"shading.light_intensity",
          ParamKind::Number,
          {},
          "key light intensity (multiplies its colour)",
          ParamRange{0, 1000}},
         J4D_FIELD(shading.light.intensity)},
        {{"shading.light_shadows", ParamKind::Enum, TOGGLE_NAMES, "whether the key light casts shadows"},
         J4D_FIELD(shading.light.shadows)},
        {{"shading.fill.direction", ParamKind::Vector4, XYZW, "4D world direction toward the fill light"},
         J4D_FIELD(shading.fill.direction)},
        {{"shading.fill.color", ParamKind::Vector3, RGB, "fill light colour, linear RGB", COLOUR},
         J4D_FIELD(shading.fill.color)},
        {{"shading.fill.intensity", ParamKind::Number, {}, "fill light intensity, 0 = off", ParamRange{0, 1000}},
         J4D_FIELD(shading.fill.intensity)},
        {{"shading.fill.shadows", ParamKind::Enum, TOGGLE_NAMES, "whether the fill light casts shadows"},
         J4D_FIELD(shading.fill.shadows)},
        {{"shading.sky", ParamKind::Vector3, RGB, "hemisphere ambient from the image's up side, linear RGB", COLOUR},
         J4D_FIELD(shading.sky)},
        {{"shading.ground", ParamKind::Vector3, RGB, "hemisphere ambient from below", COLOUR},
         J4D_FIELD(shading.ground)},
        {{"shading.ambient", ParamKind::Number, {}, "share of ambient light, 0..1", ParamRange{0, 1}},
         J4D_FIELD(shading.ambient)},
        {{"shading.specular", ParamKind::Number, {}, "Phong highlight strength, 0..1", ParamRange{0, 10}},
         J4D_FIELD(shading.specular)},
        {{"shading.shininess", ParamKind::Number, {}, "Phong exponent", ParamRange{0, 10000}},
         J4D_FIELD(shading.shininess)},
        {{"shading.specular_color", ParamKind::Vector3, RGB, "highlight colour, linear RGB", COLOUR},
         J4D_FIELD(shading.specularColor)},
        {{"shading.metallic",
          ParamKind::Number,
          {},
          "0..1: tints the highlight by the surface colour",
          ParamRange{0, 1}},
         J4D_FIELD(shading.metallic)},
        {{"shading.shadows", ParamKind::Enum, SHADOWS_NAMES, "cast shadows marched in 4D"}, J4D_FIELD(shading.shadows)},
        {{"shading.shadow_softness",
          ParamKind::Number,
          {},
          "soft shadows: the light's angular radius, degrees",
          ParamRange{0, 45}},
         J4D_FIELD(shading.shadowSoftness)},
        {{"shading.ao", ParamKind::Number, {}, "ambient occlusion strength, 0..1 (0 = off)", ParamRange{0, 1}},
         J4D_FIELD(shading.ao)},
        {{"shading.ao_radius",
          ParamKind::Number,
          {},
          "reach of the occlusion taps along the normal, scene units",
          POSITIVE},
         J4D_FIELD(shading.aoRadius)},
        {{"shading.fog.density",
          ParamKind::Number,
          {},
          "fog per scene unit beyond fog.start, 0 = off",
          ParamRange{0, 1e6}},
         J4D_FIELD(shading.fog.density)},
        {{"shading.fog.start", ParamKind::Number, {}, "distance from the eye where the fog begins", NOT_NEGATIVE},
         J4D_FIELD(shading.fog.start)},
        {{"shading.fog.color", ParamKind::Vector3, RGB, "fog colour, linear RGB", COLOUR},
         J4D_FIELD(shading.fog.color)},
        {{"shading.exposure",
          ParamKind::Number,
          {},
          "stops: colours are scaled by 2^exposure before the tone curve",
          ParamRange{-20, 20}},
         J4D_FIELD(shading.exposure)},
        {{"shading.tone", ParamKind::Enum, TONE_NAMES, "tone curve: none (clip) or filmic (highlights roll off)"},
         J4D_FIELD(shading.tone)},
        {{"image.width", ParamKind::Integer, {}, "pixels", ParamRange{1, 16384}}, J4D_FIELD(image.width)},
        {{"image.height", ParamKind::Integer, {}, "pixels", ParamRange{1, 16384}}, J4D_FIELD(image.height)},
        {{"image.samples",
          ParamKind::Integer,
          {},
          "most samples per pixel (antialiasing); 1 = one ray through each pixel centre",
          ParamRange{1, 256}},
         J4D_FIELD(image.samples)},
        {{"image.adaptive", ParamKind::Enum, TOGGLE_NAMES,
          "refine only pixels whose neighbourhood differs in hit/miss, depth or colour"},
         J4D_FIELD(image.adaptive)},
        {{"image.filter", ParamKind::Enum, FILTER_NAMES,
          "how a pixel's samples spread: a box over the pixel, or a Gaussian of sigma 0.35 px"},
         J4D_FIELD(image.filter)},
        {{"image.background", ParamKind::Enum, IMAGE_BACKGROUND_NAMES,
          "opaque: misses show shading.background; transparent: they are 0, RGB premultiplied by A (compositing)"},
         J4D_FIELD(image.background)},
    });
    return table;
}
#undef J4D_FIELD

}  // namespace detail

const std::vector<ParamInfo>& sceneParams() {
    static const std::vector<ParamInfo> infos = [] {
        std::vector<ParamInfo> v;
        for (const auto& e : detail::paramEntries()) v.push_back(e.info);
        return v;
    }();
    return infos;
}

}  // namespace j4d
