#include "scene/scene.h"

#include "core/check.h"

namespace j4d {

namespace {
// The tables hold literals, so data() is a NUL-terminated C string.
template <class E, size_t N>
const char* nameOf(const std::array<std::string_view, N>& names, E e) {
    J4D_CHECK(size_t(e) < N);
    return names[size_t(e)].data();
}
}  // namespace

const char* toString(Algebra a) {
    return nameOf(ALGEBRA_NAMES, a);
}
const char* toString(Method m) {
    return nameOf(METHOD_NAMES, m);
}
const char* toString(Normals n) {
    return nameOf(NORMALS_NAMES, n);
}
const char* toString(Filter f) {
    return nameOf(FILTER_NAMES, f);
}

}  // namespace j4d
