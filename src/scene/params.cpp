#include "scene/params.h"

#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <type_traits>
#include <variant>

#include "core/check.h"
#include "core/error.h"
#include "scene/camera_frame.h"

namespace j4d {

namespace {

// A typed reference to one Scene field: a function returning the field itself. Enums go
// through EnumField, which converts to and from the index into the key's choices.
template <class T>
using Field = T& (*)(Scene&);

struct EnumField {
    int (*get)(const Scene&) = nullptr;
    void (*set)(Scene&, int) = nullptr;
};

using FieldRef =
    std::variant<Field<double>, Field<int>, Field<std::optional<double>>, Field<Vec3>, Field<Vec4>, EnumField,
                 Field<Vec2>>;

/// Wraps a capture-less lambda `Scene& -> T&` into the FieldRef alternative for T.
template <class F>
FieldRef makeField(F) {
    using T = std::remove_reference_t<std::invoke_result_t<F, Scene&>>;
    if constexpr (std::is_enum_v<T>) {
        return EnumField{[](const Scene& s) { return int(F{}(const_cast<Scene&>(s))); },
                         [](Scene& s, int v) { F{}(s) = T(v); }};
    } else {
        return Field<T>(F{});
    }
}

struct Entry {
    ParamInfo info;
    FieldRef ref;
};

// The type a kind's field must have.
template <ParamKind K>
struct KindField;
template <>
struct KindField<ParamKind::Number> {
    using type = Field<double>;
};
template <>
struct KindField<ParamKind::Integer> {
    using type = Field<int>;
};
template <>
struct KindField<ParamKind::NumberOrAuto> {
    using type = Field<std::optional<double>>;
};
template <>
struct KindField<ParamKind::Vector3> {
    using type = Field<Vec3>;
};
template <>
struct KindField<ParamKind::Vector2> {
    using type = Field<Vec2>;
};
template <>
struct KindField<ParamKind::Vector4> {
    using type = Field<Vec4>;
};
template <>
struct KindField<ParamKind::Enum> {
    using type = EnumField;
};

bool kindMatches(const Entry& e) {
    switch (e.info.kind) {
        case ParamKind::Number:
            return std::holds_alternative<KindField<ParamKind::Number>::type>(e.ref);
        case ParamKind::Integer:
            return std::holds_alternative<KindField<ParamKind::Integer>::type>(e.ref);
        case ParamKind::NumberOrAuto:
            return std::holds_alternative<KindField<ParamKind::NumberOrAuto>::type>(e.ref);
        case ParamKind::Vector3:
            return std::holds_alternative<KindField<ParamKind::Vector3>::type>(e.ref) && e.info.choices.size() == 3;
        case ParamKind::Vector4:
            return std::holds_alternative<KindField<ParamKind::Vector4>::type>(e.ref) && e.info.choices.size() == 4;
        case ParamKind::Vector2:
            return std::holds_alternative<KindField<ParamKind::Vector2>::type>(e.ref) && e.info.choices.size() == 2;
        case ParamKind::Enum:
            return std::holds_alternative<KindField<ParamKind::Enum>::type>(e.ref) && !e.info.choices.empty();
    }
    return false;
}

constexpr std::array<std::string_view, 4> XYZW{"x", "y", "z", "w"};
constexpr std::array<std::string_view, 4> RIJK{"r", "i", "j", "k"};
constexpr std::array<std::string_view, 3> RGB{"r", "g", "b"};
constexpr std::array<std::string_view, 2> XY{"x", "y"};

#define J4D_FIELD(expr) makeField([](Scene & s) -> auto& { return s.expr; })

const std::vector<Entry>& entries() {
    static const std::vector<Entry> table = {
        {{"fractal.algebra", ParamKind::Enum, ALGEBRA_NAMES,
          "multiplication rules of f(q) = q^2 + mu (paper eqs. 3, 13, 14, 15)"},
         J4D_FIELD(fractal.algebra)},
        {{"fractal.mu", ParamKind::Vector4, RIJK, "the constant mu, components (1, i, j, k)"}, J4D_FIELD(fractal.mu)},
        {{"fractal.max_iterations", ParamKind::Integer, {}, "n: iterations before a point counts as inside"},
         J4D_FIELD(fractal.maxIterations)},
        {{"fractal.bailout", ParamKind::Number, {}, "a point escapes once the norm of q_k exceeds it"},
         J4D_FIELD(fractal.bailout)},
        {{"camera.position", ParamKind::Vector4, XYZW, "eye point (x, y, z, w)"}, J4D_FIELD(camera.position)},
        {{"camera.target", ParamKind::Vector4, XYZW, "point looked at"}, J4D_FIELD(camera.target)},
        {{"camera.up", ParamKind::Vector4, XYZW, "image up direction"}, J4D_FIELD(camera.up)},
        {{"camera.limbo", ParamKind::Vector4, XYZW, "the image space is perpendicular to it"}, J4D_FIELD(camera.limbo)},
        {{"camera.fov", ParamKind::Number, {}, "vertical field of view, degrees"}, J4D_FIELD(camera.fov)},
        {{"camera.rotate.xy", ParamKind::Number, {}, "turn the camera about the target in the x-y plane, degrees"},
         J4D_FIELD(camera.rotate.xy)},
        {{"camera.rotate.xz", ParamKind::Number, {}, "same, x-z plane"}, J4D_FIELD(camera.rotate.xz)},
        {{"camera.rotate.xw", ParamKind::Number, {}, "same, x-w plane"}, J4D_FIELD(camera.rotate.xw)},
        {{"camera.rotate.yz", ParamKind::Number, {}, "same, y-z plane"}, J4D_FIELD(camera.rotate.yz)},
        {{"camera.rotate.yw", ParamKind::Number, {}, "same, y-w plane"}, J4D_FIELD(camera.rotate.yw)},
        {{"camera.rotate.zw", ParamKind::Number, {}, "same, z-w plane"}, J4D_FIELD(camera.rotate.zw)},
        {{"camera.shutter", ParamKind::Number, {},
          "motion blur: fraction of the frame interval the shutter is open, 0..1 (0 = off, 0.5 = 180 degrees)"},
         J4D_FIELD(camera.shutter)},
        {{"camera.shutter_position", ParamKind::Enum, SHUTTER_POSITION_NAMES,
          "where the open shutter lies: centred on the frame's time, opening or closing at it"},
         J4D_FIELD(camera.shutterPosition)},
        {{"camera.aperture", ParamKind::Number, {}, "depth of field: lens radius, scene units (0 = pinhole)"},
         J4D_FIELD(camera.aperture)},
        {{"camera.focus_distance", ParamKind::NumberOrAuto, {},
          "distance in focus along the view direction, or auto (the target's distance)"},
         J4D_FIELD(camera.focusDistance)},
        {{"camera.focus_pixel", ParamKind::Vector2, XY,
          "focus on this pixel's centre hit, each frame (negative = off: focus_distance)"},
         J4D_FIELD(camera.focusPixel)},
        {{"camera.bokeh_blades", ParamKind::Integer, {}, "sides of the aperture polygon (0 = round, else 3..16)"},
         J4D_FIELD(camera.bokehBlades)},
        {{"camera.bokeh_rotation", ParamKind::Number, {}, "turn of the aperture polygon, degrees"},
         J4D_FIELD(camera.bokehRotation)},
        {{"march.method", ParamKind::Enum, METHOD_NAMES, "how rays find the surface"}, J4D_FIELD(march.method)},
        {{"march.z_resolution", ParamKind::Integer, {}, "samples between near and far"}, J4D_FIELD(march.zResolution)},
        {{"march.post_steps", ParamKind::Integer, {}, "bisection steps after the first inside sample"},
         J4D_FIELD(march.postSteps)},
        {{"march.near", ParamKind::NumberOrAuto, {}, "start of the scan along each ray, or auto"},
         J4D_FIELD(march.nearPlane)},
        {{"march.far", ParamKind::NumberOrAuto, {}, "end of the scan along each ray, or auto"},
         J4D_FIELD(march.farPlane)},
        {{"march.de_safety", ParamKind::Number, {}, "fraction of the distance estimate taken per step"},
         J4D_FIELD(march.deSafety)},
        {{"march.de_max_steps", ParamKind::Integer, {}, "de: estimates per ray before giving up"},
         J4D_FIELD(march.deMaxSteps)},
        {{"march.de_epsilon", ParamKind::Number, {}, "de: hit when the estimate is below this many pixel footprints"},
         J4D_FIELD(march.deEpsilon)},
        {{"cut.plane1.normal", ParamKind::Vector4, XYZW,
          "cut plane 1: 4D normal toward the side it removes (any length; all zero = off)"},
         J4D_FIELD(cut.planes[0].normal)},
        {{"cut.plane1.offset",
          ParamKind::Number,
          {},
          "cut plane 1: keeps the points p with dot(n, p) <= offset, n the unit normal (scene units)"},
         J4D_FIELD(cut.planes[0].offset)},
        {{"cut.plane2.normal", ParamKind::Vector4, XYZW, "cut plane 2: normal (see cut.plane1.normal)"},
         J4D_FIELD(cut.planes[1].normal)},
        {{"cut.plane2.offset", ParamKind::Number, {}, "cut plane 2: offset (see cut.plane1.offset)"},
         J4D_FIELD(cut.planes[1].offset)},
        {{"cut.plane3.normal", ParamKind::Vector4, XYZW, "cut plane 3: normal (see cut.plane1.normal)"},
         J4D_FIELD(cut.planes[2].normal)},
        {{"cut.plane3.offset", ParamKind::Number, {}, "cut plane 3: offset (see cut.plane1.offset)"},
         J4D_FIELD(cut.planes[2].offset)},
        {{"cut.remove", ParamKind::Enum, CUT_REMOVE_NAMES,
          "each: every plane removes its side; overlap: only where all their removed sides overlap"},
         J4D_FIELD(cut.remove)},
        {{"shading.preset", ParamKind::Enum, PRESET_NAMES,
          "studio (shadows, AO, gradient background, filmic) or paper (section 5.2); keys set next to it override it"},
         J4D_FIELD(shading.preset)},
        {{"shading.normals", ParamKind::Enum, NORMALS_NAMES, "how surface normals are estimated"},
         J4D_FIELD(shading.normals)},
        {{"shading.color", ParamKind::Vector3, RGB, "surface colour (flat colouring), linear RGB"},
         J4D_FIELD(shading.color)},
        {{"shading.coloring", ParamKind::Enum, COLORING_NAMES,
          "surface colour: flat, or the palette over the potential, an orbit trap or the hit's w"},
         J4D_FIELD(shading.coloring)},
        {{"shading.palette.low", ParamKind::Vector3, RGB, "palette stop at 0, linear RGB"},
         J4D_FIELD(shading.palette.low)},
        {{"shading.palette.mid", ParamKind::Vector3, RGB, "palette stop at 0.5"}, J4D_FIELD(shading.palette.mid)},
        {{"shading.palette.high", ParamKind::Vector3, RGB, "palette stop at 1"}, J4D_FIELD(shading.palette.high)},
        {{"shading.palette.offset", ParamKind::Number, {}, "palette position = offset + scale * value"},
         J4D_FIELD(shading.palette.offset)},
        {{"shading.palette.scale", ParamKind::Number, {}, "see palette.offset"}, J4D_FIELD(shading.palette.scale)},
        {{"shading.trap", ParamKind::Vector4, XYZW, "orbit_trap: 4D point the orbit's closest approach is measured to"},
         J4D_FIELD(shading.trap)},
        {{"shading.background.top", ParamKind::Vector3, RGB, "colour where rays miss, top of the image, linear RGB"},
         J4D_FIELD(shading.background.top)},
        {{"shading.background.bottom", ParamKind::Vector3, RGB, "the same at the bottom (vertical gradient)"},
         J4D_FIELD(shading.background.bottom)},
        {{"shading.light", ParamKind::Vector4, XYZW, "4D world direction toward the key light"},
         J4D_FIELD(shading.light.direction)},
        {{"shading.light_color", ParamKind::Vector3, RGB, "key light colour, linear RGB"},
         J4D_FIELD(shading.light.color)},
        {{"shading.light_intensity", ParamKind::Number, {}, "key light intensity (multiplies its colour)"},
         J4D_FIELD(shading.light.intensity)},
        {{"shading.light_shadows", ParamKind::Enum, TOGGLE_NAMES, "whether the key light casts shadows"},
         J4D_FIELD(shading.light.shadows)},
        {{"shading.fill.direction", ParamKind::Vector4, XYZW, "4D world direction toward the fill light"},
         J4D_FIELD(shading.fill.direction)},
        {{"shading.fill.color", ParamKind::Vector3, RGB, "fill light colour, linear RGB"},
         J4D_FIELD(shading.fill.color)},
        {{"shading.fill.intensity", ParamKind::Number, {}, "fill light intensity, 0 = off"},
         J4D_FIELD(shading.fill.intensity)},
        {{"shading.fill.shadows", ParamKind::Enum, TOGGLE_NAMES, "whether the fill light casts shadows"},
         J4D_FIELD(shading.fill.shadows)},
        {{"shading.sky", ParamKind::Vector3, RGB, "hemisphere ambient from the image's up side, linear RGB"},
         J4D_FIELD(shading.sky)},
        {{"shading.ground", ParamKind::Vector3, RGB, "hemisphere ambient from below"}, J4D_FIELD(shading.ground)},
        {{"shading.ambient", ParamKind::Number, {}, "share of ambient light, 0..1"}, J4D_FIELD(shading.ambient)},
        {{"shading.specular", ParamKind::Number, {}, "Phong highlight strength, 0..1"}, J4D_FIELD(shading.specular)},
        {{"shading.shininess", ParamKind::Number, {}, "Phong exponent"}, J4D_FIELD(shading.shininess)},
        {{"shading.specular_color", ParamKind::Vector3, RGB, "highlight colour, linear RGB"},
         J4D_FIELD(shading.specularColor)},
        {{"shading.metallic", ParamKind::Number, {}, "0..1: tints the highlight by the surface colour"},
         J4D_FIELD(shading.metallic)},
        {{"shading.shadows", ParamKind::Enum, SHADOWS_NAMES, "cast shadows marched in 4D"}, J4D_FIELD(shading.shadows)},
        {{"shading.shadow_softness", ParamKind::Number, {}, "soft shadows: the light's angular radius, degrees"},
         J4D_FIELD(shading.shadowSoftness)},
        {{"shading.ao", ParamKind::Number, {}, "ambient occlusion strength, 0..1 (0 = off)"}, J4D_FIELD(shading.ao)},
        {{"shading.ao_radius", ParamKind::Number, {}, "reach of the occlusion taps along the normal, scene units"},
         J4D_FIELD(shading.aoRadius)},
        {{"shading.fog.density", ParamKind::Number, {}, "fog per scene unit beyond fog.start, 0 = off"},
         J4D_FIELD(shading.fog.density)},
        {{"shading.fog.start", ParamKind::Number, {}, "distance from the eye where the fog begins"},
         J4D_FIELD(shading.fog.start)},
        {{"shading.fog.color", ParamKind::Vector3, RGB, "fog colour, linear RGB"}, J4D_FIELD(shading.fog.color)},
        {{"shading.exposure", ParamKind::Number, {}, "stops: colours are scaled by 2^exposure before the tone curve"},
         J4D_FIELD(shading.exposure)},
        {{"shading.tone", ParamKind::Enum, TONE_NAMES, "tone curve: none (clip) or filmic (highlights roll off)"},
         J4D_FIELD(shading.tone)},
        {{"image.width", ParamKind::Integer, {}, "pixels"}, J4D_FIELD(image.width)},
        {{"image.height", ParamKind::Integer, {}, "pixels"}, J4D_FIELD(image.height)},
        {{"image.samples",
          ParamKind::Integer,
          {},
          "most samples per pixel (antialiasing); 1 = one ray through each pixel centre"},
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
    };
    return table;
}
#undef J4D_FIELD

const Entry& entryOf(const ParamInfo& p) {
    static const bool checked = [] {
        // A field whose type does not fit its kind is a bug in the table above.
        for (const auto& e : entries()) {
            if (!kindMatches(e))
                detail::checkFailed("the field's type matches its ParamKind", e.info.path,
                                    SourceLocation::current());
        }
        return true;
    }();
    (void)checked;
    // Fast path: p is an element of sceneParams(), which parallels entries().
    const auto& infos = sceneParams();
    std::less<const ParamInfo*> before;
    if (!before(&p, infos.data()) && before(&p, infos.data() + infos.size()))
        return entries()[size_t(&p - infos.data())];
    for (const auto& e : entries())
        if (e.info.path == p.path) return e;
    detail::checkFailed("the parameter is registered", p.path, SourceLocation::current());
}

/// The typed field of parameter p in s (the kind's type; a mismatch is a bug).
template <ParamKind K>
auto& fieldOf(const Scene& s, const ParamInfo& p) {
    J4D_CHECK(p.kind == K);
    const auto* f = std::get_if<typename KindField<K>::type>(&entryOf(p).ref);
    J4D_CHECK(f != nullptr);
    return (*f)(const_cast<Scene&>(s));
}

const EnumField& enumOf(const ParamInfo& p) {
    J4D_CHECK(p.kind == ParamKind::Enum);
    const auto* f = std::get_if<EnumField>(&entryOf(p).ref);
    J4D_CHECK(f != nullptr);
    return *f;
}

}  // namespace

const std::vector<ParamInfo>& sceneParams() {
    static const std::vector<ParamInfo> infos = [] {
        std::vector<ParamInfo> v;
        for (const auto& e : entries()) v.push_back(e.info);
        return v;
    }();
    return infos;
}

static const ParamInfo* exact(const std::string& path) {
    for (const auto& p : sceneParams())
        if (p.path == path) return &p;
    return nullptr;
}

static std::optional<ParamTarget> resolveFull(const std::string& path) {
    if (const ParamInfo* p = exact(path)) return ParamTarget{p, -1, path};
    auto dot = path.rfind('.');
    if (dot == std::string::npos) return std::nullopt;
    const ParamInfo* p = exact(path.substr(0, dot));
    if (!p || numericWidth(p->kind) < 2) return std::nullopt;
    std::string comp = path.substr(dot + 1);
    for (size_t c = 0; c < p->choices.size(); ++c)
        if (p->choices[c] == comp) return ParamTarget{p, int(c), path};
    // Vectors also accept x y z w (colour: r g b) and 0-based indices.
    if (p->kind == ParamKind::Vector4)
        for (size_t c = 0; c < 4; ++c)
            if (XYZW[c] == comp) return ParamTarget{p, int(c), p->path + "." + p->choices[c]};
    return std::nullopt;
}

std::optional<ParamTarget> resolveParam(const std::string& path) {
    if (auto t = resolveFull(path)) return t;
    // Short forms: "mu" -> "fractal.mu", "fov" -> "camera.fov", when exactly one section has it.
    std::optional<ParamTarget> found;
    for (const char* section : {"fractal.", "camera.", "march.", "cut.", "shading.", "image."}) {
        if (auto t = resolveFull(section + path)) {
            if (found) return std::nullopt;
            found = t;
        }
    }
    return found;
}

std::vector<std::string> allParamPaths() {
    std::vector<std::string> v;
    for (const auto& e : entries()) {
        v.push_back(e.info.path);
        if (numericWidth(e.info.kind) > 1)
            for (const auto& c : e.info.choices) v.push_back(e.info.path + "." + c);
    }
    return v;
}

int numericWidth(ParamKind kind) {
    switch (kind) {
        case ParamKind::Vector2:
            return 2;
        case ParamKind::Vector3:
            return 3;
        case ParamKind::Vector4:
            return 4;
        case ParamKind::Enum:
            return 0;
        default:
            return 1;
    }
}

int targetWidth(const ParamTarget& t) {
    return t.component >= 0 ? 1 : numericWidth(t.param->kind);
}

std::vector<double> getNumeric(const Scene& s, const ParamTarget& t) {
    J4D_CHECK(t.param != nullptr);
    const ParamInfo& p = *t.param;
    std::vector<double> v;
    switch (p.kind) {
        case ParamKind::Number:
            v = {fieldOf<ParamKind::Number>(s, p)};
            break;
        case ParamKind::Integer:
            v = {double(fieldOf<ParamKind::Integer>(s, p))};
            break;
        case ParamKind::NumberOrAuto: {
            const auto& o = fieldOf<ParamKind::NumberOrAuto>(s, p);
            v = {o ? *o : std::nan("")};
            break;
        }
        case ParamKind::Vector3: {
            const Vec3& x = fieldOf<ParamKind::Vector3>(s, p);
            v = {x[0], x[1], x[2]};
            break;
        }
        case ParamKind::Vector4: {
            const Vec4& x = fieldOf<ParamKind::Vector4>(s, p);
            v = {x[0], x[1], x[2], x[3]};
            break;
        }
        case ParamKind::Vector2: {
            const Vec2& x = fieldOf<ParamKind::Vector2>(s, p);
            v = {x[0], x[1]};
            break;
        }
        case ParamKind::Enum:
            J4D_CHECK(!"getNumeric on a choice key");
    }
    if (t.component >= 0) {
        J4D_CHECK(size_t(t.component) < v.size());
        return {v[size_t(t.component)]};
    }
    return v;
}

void setNumeric(Scene& s, const ParamTarget& t, const std::vector<double>& value) {
    J4D_CHECK(t.param != nullptr);
    const ParamInfo& p = *t.param;
    J4D_CHECK_EQ(value.size(), size_t(targetWidth(t)));
    std::vector<double> v = value;
    if (t.component >= 0) {
        v = getNumeric(s, ParamTarget{t.param, -1, p.path});
        J4D_CHECK(size_t(t.component) < v.size());
        v[size_t(t.component)] = value[0];
    }
    switch (p.kind) {
        case ParamKind::Number:
            fieldOf<ParamKind::Number>(s, p) = v[0];
            break;
        case ParamKind::Integer: {
            double x = std::round(v[0]);
            fieldOf<ParamKind::Integer>(s, p) = std::isfinite(x) && std::abs(x) < 2e9 ? int(x) : -1;
            break;
        }
        case ParamKind::NumberOrAuto:
            fieldOf<ParamKind::NumberOrAuto>(s, p) = v[0];
            break;
        case ParamKind::Vector3:
            fieldOf<ParamKind::Vector3>(s, p) = Vec3(v[0], v[1], v[2]);
            break;
        case ParamKind::Vector4:
            fieldOf<ParamKind::Vector4>(s, p) = Vec4(v[0], v[1], v[2], v[3]);
            break;
        case ParamKind::Vector2:
            fieldOf<ParamKind::Vector2>(s, p) = Vec2(v[0], v[1]);
            break;
        case ParamKind::Enum:
            J4D_CHECK(!"setNumeric on a choice key");
    }
}

bool isAuto(const Scene& s, const ParamInfo& p) {
    return p.kind == ParamKind::NumberOrAuto && !fieldOf<ParamKind::NumberOrAuto>(s, p).has_value();
}

void setAuto(Scene& s, const ParamInfo& p) {
    fieldOf<ParamKind::NumberOrAuto>(s, p).reset();
}

std::string getEnum(const Scene& s, const ParamInfo& p) {
    int i = enumOf(p).get(s);
    J4D_CHECK(i >= 0 && size_t(i) < p.choices.size());
    return p.choices[size_t(i)];
}

bool setEnum(Scene& s, const ParamInfo& p, const std::string& name) {
    for (size_t i = 0; i < p.choices.size(); ++i)
        if (p.choices[i] == name) {
            enumOf(p).set(s, int(i));
            return true;
        }
    return false;
}

std::string sceneToYaml(const Scene& s) {
    // Grouped by section; numbers in shortest round-trip form so the file reloads bit for bit.
    std::ostringstream out;
    std::string section, sub;
    for (const auto& p : sceneParams()) {
        auto first = p.path.find('.');
        std::string sec = p.path.substr(0, first);
        std::string rest = p.path.substr(first + 1);
        if (sec != section) {
            out << sec << ":\n";
            section = sec;
            sub.clear();
        }
        std::string indent = "  ";
        if (auto d = rest.find('.'); d != std::string::npos) {
            std::string group = rest.substr(0, d);
            if (group != sub) {
                out << "  " << group << ":\n";
                sub = group;
            }
            rest = rest.substr(d + 1);
            indent = "    ";
        }
        out << indent << rest << ": ";
        if (p.kind == ParamKind::Enum) {
            out << getEnum(s, p);
        } else if (isAuto(s, p)) {
            out << "auto";
        } else {
            auto v = getNumeric(s, ParamTarget{&p, -1, p.path});
            if (v.size() == 1) {
                out << fmt::format("{}", v[0]);
            } else {
                out << "[";
                for (size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << fmt::format("{}", v[i]);
                out << "]";
            }
        }
        out << "\n";
    }
    return out.str();
}

void validateScene(const Scene& s, const std::function<SourceLoc(const std::string&)>& locOf) {
    auto fail = [&](const std::string& key, const std::string& msg) { throw InputError(locOf(key), key, msg); };
    for (const auto& p : sceneParams()) {
        if (p.kind == ParamKind::Enum || isAuto(s, p)) continue;
        for (double x : getNumeric(s, ParamTarget{&p, -1, p.path}))
            if (!std::isfinite(x)) fail(p.path, "must be a finite number");
    }
    auto range = [&](const std::string& key, double v, double lo, double hi) {
        if (v < lo || v > hi) fail(key, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
    };
    range("fractal.max_iterations", s.fractal.maxIterations, 1, 100000);
    // Magnitudes stay where the render core's arithmetic is exact: |q|^2 of an orbit beyond the
    // bailout must not overflow a double, and positions must keep float-accurate ray setup.
    if (s.fractal.bailout <= 0) fail("fractal.bailout", "must be positive");
    range("fractal.bailout", s.fractal.bailout, 0, MAX_BAILOUT);
    for (int c = 0; c < 4; ++c) {
        range("fractal.mu", s.fractal.mu[c], -MAX_COORDINATE, MAX_COORDINATE);
        range("camera.position", s.camera.position[c], -MAX_COORDINATE, MAX_COORDINATE);
        range("camera.target", s.camera.target[c], -MAX_COORDINATE, MAX_COORDINATE);
    }
    if (s.camera.fov <= 0 || s.camera.fov >= 180) fail("camera.fov", "must be between 0 and 180 degrees (exclusive)");
    range("camera.shutter", s.camera.shutter, 0, 1);
    range("camera.aperture", s.camera.aperture, 0, MAX_COORDINATE);
    if (s.camera.focusDistance && *s.camera.focusDistance <= 0) fail("camera.focus_distance", "must be positive");
    if (s.camera.bokehBlades != 0) range("camera.bokeh_blades", s.camera.bokehBlades, 3, 16);
    range("camera.bokeh_rotation", s.camera.bokehRotation, -1e6, 1e6);
    range("march.z_resolution", s.march.zResolution, 1, 10000000);
    range("march.post_steps", s.march.postSteps, 0, 60);
    if (s.march.nearPlane && *s.march.nearPlane < 0) fail("march.near", "must not be negative");
    if (s.march.nearPlane && s.march.farPlane && *s.march.farPlane <= *s.march.nearPlane)
        fail("march.far", "must be greater than march.near");
    if (s.march.farPlane && *s.march.farPlane <= 0) fail("march.far", "must be positive");
    if (s.march.deSafety <= 0 || s.march.deSafety > 1) fail("march.de_safety", "must be in (0, 1]");
    range("march.de_max_steps", s.march.deMaxSteps, 1, 1000000);
    if (s.march.deEpsilon <= 0) fail("march.de_epsilon", "must be positive");
    const ShadingParams& sh = s.shading;
    for (int k = 0; k < CUT_PLANES; ++k) {
        const CutPlane& c = s.cut.planes[size_t(k)];
        const std::string key = fmt::format("cut.plane{}", k + 1);
        for (int i = 0; i < 4; ++i) range(key + ".normal", c.normal[i], -MAX_COORDINATE, MAX_COORDINATE);
        range(key + ".offset", c.offset, -MAX_COORDINATE, MAX_COORDINATE);
    }
    range("shading.ambient", sh.ambient, 0, 1);
    range("shading.specular", sh.specular, 0, 10);
    range("shading.shininess", sh.shininess, 0, 10000);
    range("shading.metallic", sh.metallic, 0, 1);
    if (glm::length(sh.light.direction) == 0) fail("shading.light", "must not be the zero vector");
    if (glm::length(sh.fill.direction) == 0) fail("shading.fill.direction", "must not be the zero vector");
    range("shading.light_intensity", sh.light.intensity, 0, 1000);
    range("shading.fill.intensity", sh.fill.intensity, 0, 1000);
    range("shading.shadow_softness", sh.shadowSoftness, 0, 45);
    range("shading.ao", sh.ao, 0, 1);
    if (sh.aoRadius <= 0) fail("shading.ao_radius", "must be positive");
    range("shading.fog.density", sh.fog.density, 0, 1e6);
    if (sh.fog.start < 0) fail("shading.fog.start", "must not be negative");
    range("shading.exposure", sh.exposure, -20, 20);
    for (const auto& p : sceneParams())  // colours: no negative light
        if (p.kind == ParamKind::Vector3)
            for (double x : getNumeric(s, ParamTarget{&p, -1, p.path}))
                if (x < 0) fail(p.path, fmt::format("{} is negative; colours are linear RGB, 0 or more", x));
    range("image.width", s.image.width, 1, 16384);
    range("image.height", s.image.height, 1, 16384);
    range("image.samples", s.image.samples, 1, 256);
    if (double(s.image.width) * s.image.height > 100e6) fail("image.width", "the image has more than 100 megapixels");
    if (const Vec2 f = s.camera.focusPixel; (f.x >= 0 || f.y >= 0) && !(f.x >= 0 && f.x < s.image.width &&
                                                                     f.y >= 0 && f.y < s.image.height))
        fail("camera.focus_pixel", fmt::format("[{}, {}] is outside the {}x{} image (negative = off)", f.x, f.y,
                                               s.image.width, s.image.height));
    std::string key, why;
    if (!cameraProblem(s.camera, key, why)) return;
    fail(key, why);
}

}  // namespace j4d
