// The registry's accessors: resolving key paths and reading or writing a key's value in a Scene.

#include <cmath>

#include "core/check.h"
#include "scene/param_fields.h"
#include "scene/params.h"

namespace j4d {

using namespace detail;

namespace {

const Entry& entryOf(const ParamInfo& p) {
    // Fast path: p is an element of sceneParams(), which parallels paramEntries().
    const auto& infos = sceneParams();
    std::less<const ParamInfo*> before;
    if (!before(&p, infos.data()) && before(&p, infos.data() + infos.size()))
        return paramEntries()[size_t(&p - infos.data())];
    for (const auto& e : paramEntries())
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
    for (const auto& e : paramEntries()) {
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

}  // namespace j4d
