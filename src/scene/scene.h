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
enum class Toggle { Off, On };  // a yes/no key (YAML false/true), an enum so it steps in tracks

struct FractalParams {
    Algebra algebra = Algebra::Quaternion;  // quaternion | hypercomplex | cquat | commutative
    Vec4 mu{-0.803762, -0.40615, 0, 0};     // the constant, components (1, i, j, k)
    int maxIterations = 8;                  // n: iterations of f before a point counts as inside
    double bailout = 4.0;                   // a point escapes once |q_k| > bailout
};

/// Rotations applied to the whole camera frame about the target, in degrees, in the order
/// xy, xz, xw, yz, yw, zw. Each turns the first axis toward the second.
struct CameraRotation {
    double xy = 0, xz = 0, xw = 0, yz = 0, yw = 0, zw = 0;
};

struct CameraParams {
    Vec4 position{0, 0, 3, 0};  // eye point in 4D (x, y, z, w)
    Vec4 target{0, 0, 0, 0};    // point looked at
    Vec4 up{0, 1, 0, 0};        // image up, made orthogonal to forward and limbo
    Vec4 limbo{0, 0, 0, 1};     // the image space is perpendicular to it (paper section 4)
    double fov = 40;            // vertical field of view, degrees
    CameraRotation rotate;      // animation helper: turns position, up and limbo about the target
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

struct ShadingParams {
    Normals normals = Normals::Gradient;  // zbuffer2 | zbuffer4 | zbuffer8 | gradient
    Vec3 color{0.85, 0.55, 0.3};          // surface albedo
    Vec3 background{0, 0, 0};             // colour of rays that miss
    Vec4 light{-1, 1, 1, 0};              // 4D world direction toward the light
    double ambient = 0.1;                 // light reaching every surface point
    double specular = 0.5;                // strength of the Phong highlight (paper section 5.2)
    double shininess = 32;                // Phong exponent
};

struct ImageParams {
    int width = 640;                   // pixels
    int height = 480;                  // pixels
    int samples = 16;                  // most samples per pixel (1 = one ray through each pixel centre)
    Toggle adaptive = Toggle::On;    // true: only pixels whose 1-sample neighbourhood differs get more
    Filter filter = Filter::Gaussian;  // box | gaussian: how a pixel's samples are spread (render/sampling.h)
};

struct Scene {
    FractalParams fractal;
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
inline constexpr std::array<std::string_view, 2> TOGGLE_NAMES{"false", "true"};

const char* toString(Algebra a);
const char* toString(Method m);
const char* toString(Normals n);
const char* toString(Filter f);

}  // namespace j4d
