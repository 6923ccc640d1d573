#include "scene/scene.h"

namespace j4d {

const char* toString(Algebra a) {
    switch (a) {
        case Algebra::Quaternion:
            return "quaternion";
        case Algebra::Hypercomplex:
            return "hypercomplex";
        case Algebra::CQuat:
            return "cquat";
        case Algebra::Commutative:
            return "commutative";
    }
    return "?";
}
const char* toString(Method m) {
    switch (m) {
        case Method::Fixed:
            return "fixed";
        case Method::PostStep:
            return "poststep";
        case Method::DE:
            return "de";
        case Method::Hybrid:
            return "hybrid";
    }
    return "?";
}
const char* toString(Normals n) {
    switch (n) {
        case Normals::ZBuffer2:
            return "zbuffer2";
        case Normals::ZBuffer4:
            return "zbuffer4";
        case Normals::ZBuffer8:
            return "zbuffer8";
        case Normals::Gradient:
            return "gradient";
    }
    return "?";
}

}  // namespace j4d
