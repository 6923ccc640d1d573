#include "render/camera.h"

#include <cmath>
#include <numbers>

#include "core/check.h"

namespace j4d {

Camera makeCamera(const CameraParams& params, int width, int height) {
    J4D_CHECK(width > 0 && height > 0);
    CameraParams p = applyRotation(params);
    CameraFrame fr = cameraFrame(p);
    Camera c;
    c.eye = p.position;
    c.forward = fr.forward;
    c.limbo = fr.limbo;
    c.up = fr.up;
    c.right = fr.right;
    c.tanHalfFov = std::tan(p.fov * std::numbers::pi / 360.0);
    c.width = width;
    c.height = height;
    c.xScale = 2.0 / width;
    c.yScale = 2.0 / height;
    c.aspectTan = double(width) / height * c.tanHalfFov;
    return c;
}

}  // namespace j4d
