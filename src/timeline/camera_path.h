#pragma once
// Flight paths (camera.path): the camera flies along its camera.position track (its keys are
// the path's points; `smooth` keys make it a Catmull-Rom curve through them) and looks ahead
// along it, rolling into turns.
//
//   camera.path.look_ahead  s > 0: target = the position s seconds later on the track (past
//                           the track's end, the position plus its last motion over s)
//   camera.path.bank        b: the up vector rolls about the view axis toward the centre of
//                           the turn by atan(b a_r), a_r the path's acceleration along the
//                           image's right axis (scene units / s^2), as an aircraft in a
//                           coordinated turn under a gravity of 1 / b; camera.up is the
//                           reference it rolls from (the explicit up override)
//
// Both are keyframeable and act only in timelines with a track on camera.position; `sample`
// writes the resulting target and up, so a sampled frame renders the same as a still.

#include "scene/scene.h"

namespace j4d {

struct Timeline;

/// Sets s.camera.target (look_ahead > 0) and s.camera.up (bank != 0) of the scene of `frame`
/// from the timeline's camera.position tracks; leaves s alone where the path is off or absent.
void followPath(const Timeline& tl, double frame, Scene& s);

}  // namespace j4d
