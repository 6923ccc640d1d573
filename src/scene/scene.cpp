#include "scene/scene.h"

namespace j4d {

// The one place the names are spelled; index = the enum's value.
const std::vector<std::string> ALGEBRA_NAMES = {"quaternion", "hypercomplex", "cquat", "commutative"};
const std::vector<std::string> METHOD_NAMES = {"fixed", "poststep", "de", "hybrid"};
const std::vector<std::string> NORMALS_NAMES = {"zbuffer2", "zbuffer4", "zbuffer8", "gradient"};
const std::vector<std::string> FILTER_NAMES = {"box", "gaussian"};
const std::vector<std::string> TOGGLE_NAMES = {"false", "true"};

const char* toString(Algebra a) {
    return ALGEBRA_NAMES.at(size_t(a)).c_str();
}
const char* toString(Method m) {
    return METHOD_NAMES.at(size_t(m)).c_str();
}
const char* toString(Normals n) {
    return NORMALS_NAMES.at(size_t(n)).c_str();
}
const char* toString(Filter f) {
    return FILTER_NAMES.at(size_t(f)).c_str();
}

}  // namespace j4d
