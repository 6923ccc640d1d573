#pragma once
// The 4D camera of paper section 4: an orthonormal frame (R, U, F) spanning the 3-space the rays
// travel in, and the limbo direction L that this 3-space is perpendicular to.

#include <string>

#include "math/vec4.h"
#include "scene/camera_frame.h"
#include "scene/scene.h"

namespace j4d {

struct Camera {
    Vec4 eye;      // ray origin (after camera.rotate)
    Vec4 forward;  // F = normalize(target - eye)
    Vec4 right;    // R = normalize(cross4(U, F, L))
    Vec4 up;       // U = up made orthogonal to F and L
    Vec4 limbo;    // L = limbo made orthogonal to F
    double tanHalfFov = 0;
    int width = 0, height = 0;
    double xScale = 0, yScale = 0, aspectTan = 0;  // 2/W, 2/H, (W/H) tan(fov/2): no divisions per ray

    /// Camera-space direction (sx, sy, 1) of pixel centre (px, py); py = 0 is the top row.
    Vec3 screen(double px, double py) const {
        return {((px + 0.5) * xScale - 1.0) * aspectTan, (1.0 - (py + 0.5) * yScale) * tanHalfFov, 1.0};
    }
    /// Unit world direction of the ray through pixel centre (px, py).
    Vec4 ray(int px, int py) const { return glm::normalize(toWorld(screen(px, py))); }
    /// Maps camera-space (right, up, forward) coordinates to a world direction.
    Vec4 toWorld(const Vec3& c) const { return c.x * right + c.y * up + c.z * forward; }
    /// ray(x, y) for x = x0 .. x0 + n - 1, as four arrays of components: the same operations in
    /// the same order, so the same bits, in a loop the compiler vectorises.
    void rowRays(int x0, int y, int n, double* dx, double* dy, double* dz, double* dw) const;
};

/// The frame for a camera (scene/camera_frame.h); the parameters must pass cameraProblem() first.
Camera makeCamera(const CameraParams& p, int width, int height);

}  // namespace j4d
