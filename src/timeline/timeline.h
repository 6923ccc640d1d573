#pragma once
// A timeline: a base scene, a frame rate and length, and tracks of keyframes on scene keys.
// Frame f (0-based) samples time f / fps; an animation of `duration` seconds has exactly
// round(duration * fps) frames, so the end time itself is not rendered (loops join seamlessly).

#include <cstdint>
#include <string>
#include <vector>

#include "math/interp.h"
#include "scene/params.h"
#include "timeline/scene_doc.h"

namespace j4d {

struct Track {
    ParamTarget target;                   // the key (or component) it drives
    std::vector<Keyframe> keys;           // sorted by time (frames)
    std::vector<std::string> enumValues;  // enum tracks: one name per key (they only step)
    SourceLoc loc;                        // where the track was declared
    std::vector<SourceLoc> keyLocs;
};

struct Timeline {
    std::string file;
    SceneDoc base;  // the base scene with the timeline's own overrides
    double fps = 30;
    int frameCount = 0;
    std::vector<Track> tracks;          // whole-vector tracks first, then components (they override)
    uint64_t hash = 0;                  // of the timeline and base scene text, for provenance
    std::vector<std::string> warnings;  // legal but suspicious, "file:line:col: warning: ..."

    /// The scene of frame f (not validated).
    Scene evaluate(int frame) const;
    /// evaluate() plus validation; a bad frame is reported at the track that drives the key.
    Scene frameScene(int frame) const;
    /// Checks every frame (cheap: no rendering). Throws InputError.
    void validateAllFrames() const;
    std::string hashHex() const;
};

Timeline loadTimeline(const std::string& path);
/// Loads a timeline from YAML text; `path` names it in messages, and a `scene:` file is
/// resolved relative to its folder (the fuzz targets use a virtual name).
Timeline loadTimelineText(const std::string& text, const std::string& path);

/// True if a YAML file looks like a timeline rather than a scene (has tracks, fps, duration...).
bool looksLikeTimeline(const std::string& path);

/// The fast-draft version of a scene used by --preview: a quarter of the width and height
/// (at least 32 pixels), a quarter of the z-resolution (at least 64).
Scene previewScene(const Scene& s);

}  // namespace j4d
