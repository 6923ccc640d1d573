#pragma once
// The key registry's private half: each row's typed reference to its Scene field, shared by the
// table (params.cpp) and the accessors (param_access.cpp). Not included outside src/scene/.

#include <type_traits>
#include <variant>

#include "scene/params.h"

namespace j4d::detail {

// A typed reference to one Scene field: a function returning the field itself. Enums go
// through EnumField, which converts to and from the index into the key's choices.
template <class T>
using Field = T& (*)(Scene&);

struct EnumField {
    int (*get)(const Scene&) = nullptr;
    void (*set)(Scene&, int) = nullptr;
};

using FieldRef = std::variant<Field<double>, Field<int>, Field<std::optional<double>>, Field<Vec3>, Field<Vec4>,
                              EnumField, Field<Vec2>>;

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

/// Every row of the registry, in the order of sceneParams(); the field types are checked against
/// the kinds when the table is built.
const std::vector<Entry>& paramEntries();

constexpr std::array<std::string_view, 4> XYZW{"x", "y", "z", "w"};
constexpr std::array<std::string_view, 4> RIJK{"r", "i", "j", "k"};
constexpr std::array<std::string_view, 3> RGB{"r", "g", "b"};
constexpr std::array<std::string_view, 2> XY{"x", "y"};

}  // namespace j4d::detail
