#pragma once
// The 4D camera's orthonormal frame (paper section 4), built from the scene's camera keys:
// F = normalize(target - position), L = limbo made orthogonal to F, U = up made orthogonal to F
// and L, R = normalize(cross4(U, F, L)). Validation (cameraProblem) and the render camera
// (render/camera.h) share this one construction, so what validates is exactly what renders.

#include <string>

#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

struct CameraFrame {
    Vec4 forward, limbo, up, right;  // F, L, U, R; zero where degenerate
    double forwardLen = 0;           // |target - position|
    double limboLen = 0;             // |L before normalising| / |limbo|: 0 when limbo is lost
    double upLen = 0;                // |U before normalising| / |up|: 0 when up is lost
};

/// Position, up and limbo after camera.rotate (turned about the target); rotate is cleared.
CameraParams applyRotation(const CameraParams& p);

/// The frame of already-rotated camera parameters (call applyRotation first).
CameraFrame cameraFrame(const CameraParams& rotated);

/// True, with the offending key and a message, if the camera cannot form a frame.
bool cameraProblem(const CameraParams& p, std::string& key, std::string& why);

}  // namespace j4d
