#include "render/camera.h"

#include <cmath>
#include <numbers>

#include "fractal/queries.h"

namespace j4d {

namespace {
constexpr double DEGENERATE = 1e-9;  // relative length below which a vector counts as lost

struct Frame {
    Vec4 f, l, u, r;
    double fLen = 0, lLen = 0, uLen = 0;
};

Frame frameOf(const CameraParams& p) {
    Frame fr;
    Vec4 d = p.target - p.position;
    fr.fLen = glm::length(d);
    fr.f = fr.fLen > 0 ? d / fr.fLen : Vec4(0);
    Vec4 l = p.limbo - glm::dot(p.limbo, fr.f) * fr.f;
    double limboLen = glm::length(p.limbo);
    fr.lLen = limboLen > 0 ? glm::length(l) / limboLen : 0;
    fr.l = fr.lLen > 0 ? glm::normalize(l) : Vec4(0);
    Vec4 u = p.up - glm::dot(p.up, fr.f) * fr.f - glm::dot(p.up, fr.l) * fr.l;
    double upLen = glm::length(p.up);
    fr.uLen = upLen > 0 ? glm::length(u) / upLen : 0;
    fr.u = fr.uLen > 0 ? glm::normalize(u) : Vec4(0);
    fr.r = cross4(fr.u, fr.f, fr.l);
    if (glm::length(fr.r) > 0) fr.r = glm::normalize(fr.r);
    return fr;
}
}  // namespace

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
    Frame fr = frameOf(p);
    if (!(fr.fLen > DEGENERATE)) {
        key = "camera.position";
        why = "position and target are the same point, so there is no viewing direction";
        return true;
    }
    if (!(fr.lLen > DEGENERATE)) {
        key = "camera.limbo";
        why = glm::length(p.limbo) == 0 ? "must not be the zero vector"
                                        : "is parallel to the viewing direction (target - position)";
        return true;
    }
    if (!(fr.uLen > DEGENERATE)) {
        key = "camera.up";
        why = glm::length(p.up) == 0 ? "must not be the zero vector"
                                     : "is parallel to the viewing direction (or lies in the plane of it and limbo)";
        return true;
    }
    return false;
}

bool eyeInsideSet(const Scene& scene) {
    return insideSet(scene.fractal, applyRotation(scene.camera).position);
}

Camera makeCamera(const CameraParams& params, int width, int height) {
    CameraParams p = applyRotation(params);
    Frame fr = frameOf(p);
    Camera c;
    c.eye = p.position;
    c.forward = fr.f;
    c.limbo = fr.l;
    c.up = fr.u;
    c.right = fr.r;
    c.tanHalfFov = std::tan(p.fov * std::numbers::pi / 360.0);
    c.width = width;
    c.height = height;
    c.xScale = 2.0 / width;
    c.yScale = 2.0 / height;
    c.aspectTan = double(width) / height * c.tanHalfFov;
    return c;
}

}  // namespace j4d
