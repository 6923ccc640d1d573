#pragma once
// The registry of scene key paths ("camera.position", "fractal.mu", ...). One table drives the
// YAML loader, --set, timeline tracks, `julia4d sample` and the did-you-mean suggestions.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace j4d {

enum class ParamKind { Number, Integer, Vector3, Vector4, Enum, NumberOrAuto, Vector2 };

/// The names an Enum key accepts (index = the enum's value) or a vector's component names. Built
/// from the constexpr name tables (ALGEBRA_NAMES, XYZW, ...) or a brace list; {} for none.
struct Choices : std::vector<std::string> {
    Choices() = default;
    Choices(std::initializer_list<std::string> names) : std::vector<std::string>(names) {}
    template <size_t N>
    Choices(const std::array<std::string_view, N>& names) : std::vector<std::string>(names.begin(), names.end()) {}
};

/// Limits the render core is exact up to (an orbit's |q|^2 past the bailout stays finite in
/// double; coordinates stay far from float's limits in ray setup).
inline constexpr double MAX_BAILOUT = 1e100;
inline constexpr double MAX_COORDINATE = 1e6;  // |component| of fractal.mu, camera.position, ...

/// The interval every component of a numeric key must lie in; validateScene() checks it and the
/// Python module's keys() lists it.
struct ParamRange {
    double lo, hi;                        // +-inf where unbounded
    bool loOpen = false, hiOpen = false;  // the end itself is refused
    /// The message for a value outside ({} = the value); null: "v is out of range [lo, hi]",
    /// or "must be positive" / "must not be negative" for (0, hi] and [0, inf).
    const char* message = nullptr;
};

struct ParamInfo {
    std::string path;  // full key path, e.g. "camera.position"
    ParamKind kind;
    Choices choices;                                 // Enum: accepted names; vectors: component names
    std::string doc;                                 // one line for the README and `julia4d keys`
    std::optional<ParamRange> range = std::nullopt;  // none: any finite value (or an enum)
};

/// Every scene key, in the order `sample` writes them.
const std::vector<ParamInfo>& sceneParams();

/// A parameter or one component of it (component -1 = the whole value).
struct ParamTarget {
    const ParamInfo* param = nullptr;
    int component = -1;
    std::string path;  // canonical path, with the component suffix if any
};

/// Resolves "camera.position", "camera.position.w", "fractal.mu.i" and the short forms the
/// timeline uses ("mu", "mu.r", "fov"); nullopt if nothing matches.
std::optional<ParamTarget> resolveParam(const std::string& path);

/// Key paths a user could have meant, for did-you-mean.
std::vector<std::string> allParamPaths();

/// Number of doubles in a numeric parameter's value (1, 2, 3 or 4); 0 for enums.
int numericWidth(ParamKind kind);
/// Width of the target: 1 for a component, else numericWidth.
int targetWidth(const ParamTarget& t);

/// Numeric read/write (Integer rounds to nearest; NumberOrAuto: nullopt reads as NaN).
std::vector<double> getNumeric(const Scene& s, const ParamTarget& t);
void setNumeric(Scene& s, const ParamTarget& t, const std::vector<double>& v);
bool isAuto(const Scene& s, const ParamInfo& p);
void setAuto(Scene& s, const ParamInfo& p);
std::string getEnum(const Scene& s, const ParamInfo& p);
/// Returns false when the name is not one of p.choices.
bool setEnum(Scene& s, const ParamInfo& p, const std::string& name);

}  // namespace j4d
