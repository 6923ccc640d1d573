#include "timeline/camera_path.h"

#include <cmath>

#include "scene/camera_frame.h"
#include "timeline/timeline.h"

namespace j4d {

namespace {

/// Whether a track drives camera.position (whole or a component).
bool drivesPosition(const Track& t) {
    return t.target.param->path == "camera.position";
}

/// The camera position at `frame` from the camera.position tracks alone (others do not move it).
Vec4 positionAt(const Timeline& tl, double frame) {
    Scene s;
    s.camera.position = tl.base.scene.camera.position;
    for (const Track& t : tl.tracks)
        if (drivesPosition(t)) setNumeric(s, t.target, t.valueAt(frame, tl.varsAt(frame)));
    return s.camera.position;
}

}  // namespace

void followPath(const Timeline& tl, double frame, Scene& s) {
    CameraParams& cam = s.camera;
    if (!(cam.path.lookAhead > 0) && cam.path.bank == 0) return;
    bool any = false;
    for (const Track& t : tl.tracks) any = any || drivesPosition(t);
    if (!any) return;
    const Vec4 p = cam.position;  // this frame's, all tracks applied
    if (cam.path.lookAhead > 0) {
        const double ahead = cam.path.lookAhead * tl.fps;  // in frames
        Vec4 target = positionAt(tl, frame + ahead);
        const double scale = 1e-9 * (1 + glm::length(p));
        // Past the track's end the position holds: carry on along the last motion instead.
        if (!(glm::length(target - p) > scale)) target = p + (p - positionAt(tl, frame - ahead));
        if (glm::length(target - p) > scale) cam.target = target;
    }
    if (cam.path.bank != 0) {
        // The path's acceleration by central differences of one frame, in scene units / s^2.
        const Vec4 a = (positionAt(tl, frame + 1) - 2.0 * p + positionAt(tl, frame - 1)) * (tl.fps * tl.fps);
        const CameraFrame fr = cameraFrame(cam);  // camera.rotate turns the result later, as it turns up
        if (glm::length(fr.right) > 0 && glm::length(fr.up) > 0) {
            const double roll = std::atan(cam.path.bank * glm::dot(a, fr.right));
            cam.up = std::cos(roll) * fr.up + std::sin(roll) * fr.right;
        }
    }
}

}  // namespace j4d
