#pragma once
// The timeline the studio edits: a base scene, the frame rate and length, and tracks of keys,
// all as plain values. toYaml() writes the documented timeline format (every base-scene key
// inline, keys placed by frame, numbers in shortest round-trip form), and compile() loads that
// text with the real loader, so what the studio renders is what `julia4d animate` renders from
// the saved file, bit for bit.

#include <string>
#include <utility>
#include <vector>

#include "math/interp.h"
#include "scene/scene.h"
#include "timeline/audio_track.h"
#include "timeline/scene_doc.h"
#include "timeline/timeline.h"

namespace j4d::studio {

struct EditKey {
    double frame = 0;           // key position in frames (the loader's Keyframe::time)
    std::vector<double> value;  // numeric tracks
    std::string choice;         // enum tracks (they only step)
    Interp interp = Interp::Smooth;
    std::vector<double> in, out;  // bezier controls, kept from a loaded file
};

struct EditTrack {
    std::string path;  // canonical key path, e.g. "camera.position" or "fractal.mu.i"
    bool isEnum = false;
    std::vector<EditKey> keys;  // sorted by frame, no two at the same frame
    // The other track forms (the timeline format's `expr`, `audio` and `add`), kept as text and
    // numbers so that saving writes them back: a formula track has no keys.
    std::vector<std::string> expr;  // one formula per component: the value is the formula
    std::vector<std::string> add;   // formulas added to the value of any form
    bool isAudio = false;           // the value follows a band of the soundtrack
    AudioBand band;
    std::vector<double> audioLo, audioHi;  // the range the band's 0..1 maps to
    /// Keys can be set on it (not a formula or audio track).
    bool keyed() const { return expr.empty() && !isAudio; }
};

struct EditTimeline {
    Scene base;
    double fps = 30;
    int fpsNum = 0, fpsDen = 1;  // the exact rate as loaded (30000/1001); 0 = write fps as a number
    int frames = 90;
    std::vector<EditTrack> tracks;
    std::string audio;  // the soundtrack (`audio:`), an absolute path; "" = none

    /// Every track form and the soundtrack are kept (formula text as written).
    static EditTimeline fromTimeline(const Timeline& tl);
    /// A scene file opened in the studio: no tracks yet, `frames` long.
    static EditTimeline fromScene(const Scene& s, double fps = 30, int frames = 90);

    /// The timeline as YAML in the documented format; `audioAs` is written as `audio:` (the
    /// soundtrack's path relative to where the file goes; "" = the absolute `audio`).
    std::string toYaml(const std::string& audioAs = "") const;

    /// Sets (or replaces) a key at `frame` on each path, creating tracks as needed. Values are
    /// YAML text as --set takes them ("[0, 0, 3, 0]", "0.5", "hybrid"); enum keys always step.
    /// Throws InputError (located at "studio") for an unknown path or a bad value.
    void setKeys(double frame, const std::vector<std::pair<std::string, std::string>>& values, Interp interp);
    /// Formula and audio tracks take no keys: setKeys() leaves them as they are.
    /// Removes every key at `frame` (keyed tracks left without keys go too); false if there was none.
    bool deleteKeys(double frame);
    /// Moves every key at `from` to `to`; throws InputError if a key already sits at `to`.
    bool moveKeys(double from, double to);
    /// The frames that hold at least one key, ascending.
    std::vector<double> keyFrames() const;
};

/// applyOverride() of "key=value" given as line `line` of a request body: errors are located at
/// "request:LINE:COLUMN" (the column counts in that line), not at a --set option.
void applyRequestLine(SceneDoc& doc, const std::string& key, const std::string& value, int line);

/// Loads text with loadTimeline() (from an in-memory file, nothing is written to disk) and
/// checks every frame; errors name `name` instead of the in-memory file.
Timeline compileTimeline(const std::string& yaml, const std::string& name);

/// Interp from its YAML name; throws InputError for an unknown one.
Interp parseInterpName(const std::string& name);

}  // namespace j4d::studio
