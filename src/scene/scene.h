#pragma once
// Plain value structs describing one frame. Defaults live here and nowhere else.
// Units: lengths in scene units, angles in degrees, colours linear RGB in [0, 1].

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "math/algebra.h"
#include "math/vec4.h"

namespace j4d {

enum class Method { Fixed, PostStep, DE, Hybrid };
enum class Normals { ZBuffer2, ZBuffer4, ZBuffer8, Gradient };
enum class Filter { Box, Gaussian };

/// fractal.detail (docs/detail.md): fixed iterates n times everywhere (the paper's membership);
/// pixel takes a real iteration level that follows the pixel footprint along each ray.
enum class Detail { Fixed, Pixel };

struct FractalParams {
    Algebra algebra = Algebra::Quaternion;  // quaternion | hypercomplex | cquat | commutative
    Vec4 mu{-0.803762, -0.40615, 0, 0};     // the constant, components (1, i, j, k)
    int maxIterations = 8;                  // n: iterations of f before a point counts as inside
    double bailout = 4.0;                   // a point escapes once |q_k| > bailout
    Detail detail = Detail::Fixed;          // fixed | pixel
    double detailStrength = 1;              // pixel: levels gained per halving of the footprint
};

/// Rotations applied to the whole camera frame about the target, in degrees, in the order
/// xy, xz, xw, yz, yw, zw. Each turns the first axis toward the second.
struct CameraRotation {
    double xy = 0, xz = 0, xw = 0, yz = 0, yw = 0, zw = 0;
};

/// Where the open shutter lies around the frame's time (render/lens.h).
enum class ShutterPosition { Centred, Opening, Closing };

/// camera.path (timeline/camera_path.h): in a timeline with a camera.position track, the view
/// looks ahead along the track and rolls into its turns.
struct CameraPathParams {
    double lookAhead = 0;  // seconds: the target is the position this much later (0 = off: camera.target)
    double bank = 0;       // roll into turns: atan(bank * lateral acceleration); 0 = none (camera.up)
};

struct CameraParams {
    Vec4 position{0, 0, 3, 0};  // eye point in 4D (x, y, z, w)
    Vec4 target{0, 0, 0, 0};    // point looked at
    Vec4 up{0, 1, 0, 0};        // image up, made orthogonal to forward and limbo
    Vec4 limbo{0, 0, 0, 1};     // the image space is perpendicular to it (paper section 4)
    double fov = 40;            // vertical field of view, degrees
    CameraRotation rotate;      // animation helper: turns position, up and limbo about the target
    // Motion blur and depth of field (render/lens.h); the defaults are a pinhole with no shutter.
    double shutter = 0;                                         // fraction of a frame interval open; 0 = off
    ShutterPosition shutterPosition = ShutterPosition::Centred; // centred | opening | closing
    double aperture = 0;                                        // lens radius, scene units; 0 = pinhole
    std::optional<double> focusDistance;  // along forward, scene units; empty = auto (|target - position|)
    Vec2 focusPixel{-1, -1};              // [x, y]: focus on this pixel's centre hit; negative = off
    int bokehBlades = 0;                  // aperture polygon's sides; 0 = round
    double bokehRotation = 0;             // the polygon's turn, degrees
    CameraPathParams path;                // flight paths: look ahead, bank (timelines only)
};

struct MarchParams {
    Method method = Method::Hybrid;   // fixed | poststep | de | hybrid
    int zResolution = 1000;           // samples between near and far (hybrid skips most of them)
    int postSteps = 10;               // bisection steps after the first inside sample
    std::optional<double> nearPlane;  // distance along the ray; empty = auto
    std::optional<double> farPlane;   // empty = auto
    double deSafety = 0.9;            // hybrid/de: fraction of the distance estimate taken per step
    int deMaxSteps = 1000;            // de: give up on a ray after this many estimates
    double deEpsilon = 0.1;           // de: stop when the estimate is below this many pixel footprints
};

enum class Preset { Studio, Paper };
enum class Shadows { None, Hard, Soft };
enum class Coloring { Flat, Potential, OrbitTrap, W };
enum class Tone { None, Filmic };
enum class Toggle { Off, On };

/// One directional light. Directions are 4D world vectors toward the light: a component along
/// the camera's limbo leaves the image's 3-space, so its shadow rays see parts of the 4D set
/// the camera does not (README, "Light and material").
struct LightParams {
    Vec4 direction{-1, 1, 1, 0};  // toward the light, world 4D
    Vec3 color{1, 1, 1};          // linear RGB
    double intensity = 1;         // multiplies color
    Toggle shadows = Toggle::On;  // whether it casts shadows (when shading.shadows is not none)
};

/// palette.fit: none takes the colouring's value as it is; scene maps it first through the set's
/// own distribution onto the default scene's (fractal/palette_fit.h), so the palette keeps its
/// range for any constant and iteration count.
enum class PaletteFitMode { None, Scene };

/// A gradient of three colour stops over a scalar v: s = offset + scale * v, clamped to [0, 1],
/// low at 0, mid at 0.5, high at 1 (linear interpolation, linear RGB).
struct PaletteParams {
    Vec3 low{0.05, 0.18, 0.42};
    Vec3 mid{0.85, 0.55, 0.3};
    Vec3 high{0.97, 0.9, 0.72};
    double offset = 0;
    double scale = 1;
    PaletteFitMode fit = PaletteFitMode::None;  // none | scene (potential and orbit_trap colouring)
};

struct FogParams {
    double density = 0;          // per scene unit beyond start; 0 = off
    double start = 0;            // distance from the eye where fog begins
    Vec3 color{0.5, 0.5, 0.55};  // linear RGB
};

/// What cut samples (cut faces, the eye inside the set) show of the interior (render/shading.h:
/// surfaceColors, docs/flythrough.md).
struct InteriorParams {
    double opacity = 0.75;  // share of what lies behind that a stretch of the ray inside the set covers, 0..1
    double relief = 0.3;   // how far the interior's palette slope tilts the normal; 0 = flat
};

struct BackgroundParams {
    Vec3 top{0, 0, 0};     // colour of misses at the top of the image, linear RGB
    Vec3 bottom{0, 0, 0};  // at the bottom (a vertical gradient in screen space)
};

/// The shading keys. The member initialisers are the defaults and the studio preset, the one place
/// either is spelled; the paper preset is shadingPreset(Preset::Paper), in scene.cpp.
struct ShadingParams {
    Preset preset = Preset::Studio;           // studio | paper: sets every key below, which then override it
    Normals normals = Normals::Gradient;      // zbuffer2 | zbuffer4 | zbuffer8 | gradient
    Vec3 color{0.85, 0.55, 0.3};              // surface albedo (flat colouring), linear RGB
    Coloring coloring = Coloring::OrbitTrap;  // flat | potential | orbit_trap | w
    PaletteParams palette{{0.3, 0.06, 0.02}, {0.8, 0.42, 0.1}, {0.98, 0.85, 0.55}, -1.2, 2, PaletteFitMode::Scene};  // non-flat colourings
    Vec4 trap{0, 0, 0, 0};  // orbit_trap: the 4D point the orbit is measured against
    BackgroundParams background{{0.03, 0.035, 0.06}, {0.002, 0.002, 0.004}};  // colour of rays that miss
    LightParams light{{-1, 1, 1, 0}, {1.0, 0.93, 0.82}, 1.0, Toggle::On};     // the key light
    LightParams fill{{1, 0.2, 0.6, 0}, {0.5, 0.65, 1.0}, 0.25, Toggle::Off};  // the fill light
    Vec3 sky{0.55, 0.65, 0.9};                 // hemisphere ambient: light from the image's up direction
    Vec3 ground{0.3, 0.22, 0.18};              // and from below
    double ambient = 0.12;                     // share of ambient light, 0..1 (diffuse gets 1 - ambient)
    double specular = 1;                       // strength of the Phong highlight (paper section 5.2)
    double shininess = 40;                     // Phong exponent
    Vec3 specularColor{1, 1, 1};               // highlight colour, linear RGB
    double metallic = 0.7;                     // 0..1: tints the highlight by the albedo
    Shadows shadows = Shadows::Soft;           // none | hard | soft
    double shadowSoftness = 2;                 // soft: the light's angular radius, degrees
    double ao = 0.8;                           // ambient occlusion strength, 0..1 (0 = off)
    double aoRadius = 0.1;                     // reach of the occlusion taps along the normal, scene units
    FogParams fog{0, 0, {0.03, 0.035, 0.06}};  // depth cue
    double exposure = 0;                       // stops (x 2^exposure before the tone curve)
    Tone tone = Tone::Filmic;                  // none | filmic (highlights roll off instead of clipping)
    InteriorParams interior;                   // cut faces and the eye inside: the interior's colour and relief

    /// Sets every shading key to the preset's values: *this = shadingPreset(p).
    void applyPreset(Preset p);
};

/// Every shading key's value in a preset: studio is ShadingParams{}; paper is Lambert + Phong
/// with one white light on black (paper section 5.2).
const ShadingParams& shadingPreset(Preset p);

/// image.background: opaque shows shading.background where rays miss; transparent leaves it out,
/// so RGB is premultiplied by the coverage A (OpenEXR's associated alpha) for an "over" in a compositor.
enum class ImageBackground { Opaque, Transparent };

struct ImageParams {
    int width = 640;                   // pixels
    int height = 480;                  // pixels
    int samples = 16;                  // most samples per pixel (1 = one ray through each pixel centre)
    Toggle adaptive = Toggle::On;      // true: only pixels whose 1-sample neighbourhood differs get more
    Filter filter = Filter::Gaussian;  // box | gaussian: how a pixel's samples are spread (render/sampling.h)
    ImageBackground background = ImageBackground::Opaque;  // transparent: misses are 0 (premultiplied RGBA)
};

/// One cut half-space: a 4D plane that cuts the set open (Quat's cut planes). The kept side is
/// { p : dot(normal / |normal|, p) <= offset }, so the normal points into the removed side and
/// offset is the plane's signed distance from the origin along the unit normal (scene units).
/// A zero normal switches the plane off. Where a plane cuts the set, the cut face (the cap) is
/// shaded with the plane's normal and coloured like the surface.
struct CutPlane {
    Vec4 normal{0, 0, 0, 0};  // toward the removed side, world 4D; any length (normalised); 0 = off
    double offset = 0;        // signed distance of the plane from the origin along the unit normal
};

/// How the planes that are on combine: `each` removes every plane's removed side (two planes leave
/// a wedge, three a corner); `overlap` removes only the points on the removed side of every plane
/// (three planes through the centre take out one octant).
enum class CutRemove { Each, Overlap };

/// The cut planes, three fixed slots (cut.plane1 .. cut.plane3, each keyframeable).
inline constexpr int CUT_PLANES = 3;
struct CutParams {
    std::array<CutPlane, CUT_PLANES> planes;
    CutRemove remove = CutRemove::Each;  // each | overlap
};

struct Scene {
    FractalParams fractal;
    CutParams cut;
    CameraParams camera;
    MarchParams march;
    ShadingParams shading;
    ImageParams image;
};

/// The YAML names of the choices, indexed by the enum's value (the key registry uses them too).
/// The one place the names are spelled.
inline constexpr std::array<std::string_view, 4> ALGEBRA_NAMES{"quaternion", "hypercomplex", "cquat", "commutative"};
inline constexpr std::array<std::string_view, 4> METHOD_NAMES{"fixed", "poststep", "de", "hybrid"};
inline constexpr std::array<std::string_view, 4> NORMALS_NAMES{"zbuffer2", "zbuffer4", "zbuffer8", "gradient"};
inline constexpr std::array<std::string_view, 2> FILTER_NAMES{"box", "gaussian"};
inline constexpr std::array<std::string_view, 2> IMAGE_BACKGROUND_NAMES{"opaque", "transparent"};
inline constexpr std::array<std::string_view, 2> TOGGLE_NAMES{"false", "true"};
inline constexpr std::array<std::string_view, 2> PRESET_NAMES{"studio", "paper"};
inline constexpr std::array<std::string_view, 3> SHADOWS_NAMES{"none", "hard", "soft"};
inline constexpr std::array<std::string_view, 4> COLORING_NAMES{"flat", "potential", "orbit_trap", "w"};
inline constexpr std::array<std::string_view, 2> TONE_NAMES{"none", "filmic"};
inline constexpr std::array<std::string_view, 2> PALETTE_FIT_NAMES{"none", "scene"};
inline constexpr std::array<std::string_view, 2> DETAIL_NAMES{"fixed", "pixel"};
inline constexpr std::array<std::string_view, 2> CUT_REMOVE_NAMES{"each", "overlap"};
inline constexpr std::array<std::string_view, 3> SHUTTER_POSITION_NAMES{"centred", "opening", "closing"};

const char* toString(Algebra a);
const char* toString(Method m);
const char* toString(Normals n);
const char* toString(Filter f);
const char* toString(Preset p);

}  // namespace j4d
