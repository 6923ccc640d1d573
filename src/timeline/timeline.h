#pragma once
// A timeline: a base scene, a frame rate and length, and tracks of keyframes on scene keys.
// Frame f (0-based) samples time f / fps; an animation of `duration` seconds has exactly
// round(duration * fps) frames, so the end time itself is not rendered (loops join seamlessly).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/frame_limits.h"
#include "math/interp.h"
#include "scene/params.h"
#include "timeline/audio_track.h"
#include "timeline/expr.h"
#include "timeline/scene_doc.h"

namespace j4d {

struct Track {
    ParamTarget target;                   // the key (or component) it drives
    std::vector<Keyframe> keys;           // sorted by time (frames)
    std::vector<std::string> enumValues;  // enum tracks: one name per key (they only step)
    SourceLoc loc;                        // where the track was declared
    std::vector<SourceLoc> keyLocs;

    // The other forms (timeline/track_forms.cpp): a track has keys, a formula or an audio
    // envelope, and `add` formulas may ride on any of them. One formula per component.
    std::vector<std::shared_ptr<const Expr>> expr;  // non-empty: the value is the formula
    std::vector<std::shared_ptr<const Expr>> add;   // non-empty: added to the value
    std::vector<SourceLoc> exprLocs, addLocs;
    bool isAudio = false;                  // the value follows a band of the soundtrack
    AudioBand band;                        // which band, how fast it rises and falls
    std::vector<double> audioLo, audioHi;  // the range the envelope's 0..1 maps to
    std::vector<double> envelope;          // 0..1 per frame (none past the song: 0)

    /// The value at a frame: keys interpolated, the formula or the envelope, plus add. Throws
    /// InputError at the formula when it is not finite there.
    std::vector<double> valueAt(int frame, const ExprVars& vars) const { return valueAt(double(frame), vars); }
    /// The same between frames (motion blur's sub-frame times): an envelope is linear between frames.
    std::vector<double> valueAt(double frame, const ExprVars& vars) const;
};

/// Limits on a timeline, so that every input costs bounded time and memory.
inline constexpr double MAX_KEY_FRAME = 1e9;  // |frame| of a key (time * fps)
// Formula work per frame is capped by the formulas' text (evaluation costs at most a few tens of
// nanoseconds a character), so validating the longest timeline takes minutes, not hours.
inline constexpr size_t MAX_FORMULA_CHARS = 2000;            // one formula
inline constexpr size_t MAX_TIMELINE_FORMULA_CHARS = 16000;  // every formula of a timeline together
inline constexpr size_t PROGRESS_FRAMES = 100000;            // validateFrames reports progress from here

struct Timeline {
    std::string file;
    SceneDoc base;                // the base scene with the timeline's own overrides
    double fps = 30;              // frames per second, = fpsNum / fpsDen
    int fpsNum = 30, fpsDen = 1;  // the exact rate as written (24000/1001, 29.97 = 2997/100), reduced
    int frameCount = 0;
    std::vector<Track> tracks;          // whole-vector tracks first, then components (they override)
    uint64_t hash = 0;                  // of the timeline and base scene text, for provenance
    std::vector<std::string> warnings;  // legal but suspicious, "file:line:col: warning: ..."
    std::string audioFile;              // the soundtrack (`audio:`), as a path usable from here; "" = none
    SourceLoc audioLoc;
    double audioDuration = 0;  // seconds of decoded audio

    /// What formulas see at frame f: t = f / fps, f, T = frameCount / fps, fps.
    ExprVars varsAt(int frame) const { return varsAt(double(frame)); }
    ExprVars varsAt(double frame) const;

    /// The scene of frame f (not validated).
    Scene evaluate(int frame) const { return evaluate(double(frame)); }
    /// The scene at a time between frames (in frames; motion blur samples the shutter with it).
    Scene evaluate(double frame) const;
    /// evaluate() plus validation; a bad frame is reported at the track that drives the key.
    Scene frameScene(int frame) const { return frameScene(double(frame)); }
    Scene frameScene(double frame) const;
    /// Checks every frame (cheap: no rendering). Throws InputError.
    void validateAllFrames() const;
    /// Checks `frames` (increasing) in parallel, with TBB: the error thrown is the one of the
    /// first bad frame in the list, as a loop in order would throw it. perFrame(i, scene), if
    /// given, sees each valid frame's scene (concurrently, each i once); progress(done, total),
    /// if given, is called in order after each tenth of a list of PROGRESS_FRAMES or more
    /// frames. Checks for the interrupt (core/interrupt.h) at every frame.
    void validateFrames(const std::vector<int>& frames,
                        const std::function<void(size_t index, const Scene& scene)>& perFrame = {},
                        const std::function<void(size_t done, size_t total)>& progress = {}) const;
    std::string hashHex() const;
};

/// Called with each file a timeline names (its `scene:` and `audio:`, resolved against the
/// timeline's folder) before that file is opened; it throws to refuse the file. The studio walls
/// a page's files in with it, on the parsed value (so no quoting or layout gets around it).
using FileReferenceCheck = std::function<void(const std::string& path, const SourceLoc& at, const std::string& key)>;

/// Loads a timeline file. `audio: FILE` is decoded with decodeAudio; without one, a timeline
/// with a soundtrack is refused at its `audio:` key. `check` sees every named file first.
Timeline loadTimeline(const std::string& path, const AudioDecoder& decodeAudio = {},
                      const FileReferenceCheck& check = {});
/// Loads a timeline from YAML text; `path` names it in messages, and a `scene:` file is
/// resolved relative to its folder (the fuzz targets use a virtual name).
Timeline loadTimelineText(const std::string& text, const std::string& path, const AudioDecoder& decodeAudio = {},
                          const FileReferenceCheck& check = {});

/// True if a YAML file looks like a timeline rather than a scene (has tracks, fps, duration...).
bool looksLikeTimeline(const std::string& path);

/// The fast-draft version of a scene used by --preview: a quarter of the width and height
/// (at least 32 pixels), a quarter of the z-resolution (at least 64).
Scene previewScene(const Scene& s);

}  // namespace j4d
