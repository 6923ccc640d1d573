#include "render/camera.h"

#include <cmath>
#include <numbers>

#include "core/check.h"
#include "core/clones.h"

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

J4D_VECTOR_CLONES
void Camera::rowRays(int x0, int y, int n, double* dx, double* dy, double* dz, double* dw) const {
    // screen(): (sx, sy, 1); toWorld(): (sx R + sy U) + 1 F, where 1 F is F exactly; normalize():
    // v / |v| as glm computes it, v * (1 / sqrt((x^2 + y^2) + (z^2 + w^2))).
    const double sy = (1.0 - (double(y) + 0.5) * yScale) * tanHalfFov;
    const Vec4 base = sy * up;
    for (int i = 0; i < n; ++i) {
        const double sx = ((double(x0 + i) + 0.5) * xScale - 1.0) * aspectTan;
        const double vx = sx * right.x + base.x + forward.x;
        const double vy = sx * right.y + base.y + forward.y;
        const double vz = sx * right.z + base.z + forward.z;
        const double vw = sx * right.w + base.w + forward.w;
        const double inv = 1.0 / std::sqrt((vx * vx + vy * vy) + (vz * vz + vw * vw));
        dx[i] = vx * inv, dy[i] = vy * inv, dz[i] = vz * inv, dw[i] = vw * inv;
    }
}

}  // namespace j4d
