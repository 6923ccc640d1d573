#include "scene/camera_frame.h"

#include <cmath>

namespace j4d {

namespace {
constexpr double DEGENERATE = 1e-9;  // relative length below which a vector counts as lost
}

CameraFrame cameraFrame(const CameraParams& p) {
    CameraFrame fr;
    Vec4 d = p.target - p.position;
    fr.forwardLen = glm::length(d);
    fr.forward = fr.forwardLen > 0 ? d / fr.forwardLen : Vec4(0);
    Vec4 l = p.limbo - glm::dot(p.limbo, fr.forward) * fr.forward;
    double limboLen = glm::length(p.limbo);
    fr.limboLen = limboLen > 0 ? glm::length(l) / limboLen : 0;
    fr.limbo = fr.limboLen > 0 ? glm::normalize(l) : Vec4(0);
    Vec4 u = p.up - glm::dot(p.up, fr.forward) * fr.forward - glm::dot(p.up, fr.limbo) * fr.limbo;
    double upLen = glm::length(p.up);
    fr.upLen = upLen > 0 ? glm::length(u) / upLen : 0;
    fr.up = fr.upLen > 0 ? glm::normalize(u) : Vec4(0);
    fr.right = cross4(fr.up, fr.forward, fr.limbo);
    if (glm::length(fr.right) > 0) fr.right = glm::normalize(fr.right);
    return fr;
}

CameraParams applyRotation(const CameraParams& p) {
    CameraParams out = p;
    const double angles[6] = {p.rotate.xy, p.rotate.xz, p.rotate.xw, p.rotate.yz, p.rotate.yw, p.rotate.zw};
    const int planes[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    Vec4 offset = p.position - p.target;
    for (int i = 0; i < 6; ++i) {
        if (angles[i] == 0) continue;
        offset = rotatePlane(offset, planes[i][0], planes[i][1], angles[i]);
        out.up = rotatePlane(out.up, planes[i][0], planes[i][1], angles[i]);
        out.limbo = rotatePlane(out.limbo, planes[i][0], planes[i][1], angles[i]);
    }
    out.position = p.target + offset;
    out.rotate = {};
    return out;
}

bool cameraProblem(const CameraParams& params, std::string& key, std::string& why) {
    CameraParams p = applyRotation(params);
    CameraFrame fr = cameraFrame(p);
    if (!(fr.forwardLen > DEGENERATE)) {
        key = "camera.position";
        why = "position and target are the same point, so there is no viewing direction";
        return true;
    }
    if (!(fr.limboLen > DEGENERATE)) {
        key = "camera.limbo";
        why = glm::length(p.limbo) == 0 ? "must not be the zero vector"
                                        : "is parallel to the viewing direction (target - position)";
        return true;
    }
    if (!(fr.upLen > DEGENERATE)) {
        key = "camera.up";
        why = glm::length(p.up) == 0 ? "must not be the zero vector"
                                     : "is parallel to the viewing direction (or lies in the plane of it and limbo)";
        return true;
    }
    return false;
}

}  // namespace j4d
