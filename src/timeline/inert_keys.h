#pragma once
// Keys that have no effect in a scene's configuration: a colour under a colouring that ignores
// it, fog keys with the fog off, a shadow softness with hard shadows. Setting one is legal but
// almost always a mistake (the render would be byte-identical without it), so `validate` and
// every load say so, as warnings at the key.

#include <string>
#include <vector>

#include "timeline/scene_doc.h"
#include "timeline/timeline.h"

namespace j4d {

/// "file:line:col: warning: key: has no effect: why" for every key the document sets (or a
/// track drives) that the scene's configuration ignores. A rule whose condition is itself
/// driven by a track is skipped: the key may matter at some frame.
std::vector<std::string> inertKeyWarnings(const SceneDoc& doc, const std::vector<Track>& tracks = {});

}  // namespace j4d
