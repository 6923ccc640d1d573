#pragma once
// 4D vector helpers on glm::dvec4: the paper's 4D cross product and plane rotations.

#include <glm/glm.hpp>

namespace j4d {

using Vec4 = glm::dvec4;
using Vec3 = glm::dvec3;
using Vec2 = glm::dvec2;

/// The vector orthogonal to a, b and c (paper section 4); its length is the 3-volume they span.
Vec4 cross4(const Vec4& a, const Vec4& b, const Vec4& c);

/// Rotation by `degrees` in the plane of axes (a, b), a < b in 0..3 (x y z w): a turns toward b.
Vec4 rotatePlane(const Vec4& v, int a, int b, double degrees);

}  // namespace j4d
