#pragma once
// The timeline the studio edits: a base scene, the frame rate and length, and tracks of keys,
// all as plain values, plus the text of the file they came from. toYaml() patches that text
// where something was edited (studio/source_patch.h: comments, order and layout elsewhere are
// kept, formula and audio tracks too) or, for a new timeline, writes the documented format;
// compileTimeline() loads the text with the real loader, so what the studio renders is what
// `julia4d animate` renders from the saved file, bit for bit.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "math/interp.h"
#include "scene/scene.h"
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
    bool driven = false;        // a formula, audio envelope or `add` drives it: kept as written, not keyed here
    bool edited = false;        // changed since the text was read: written afresh on save
};

struct EditTimeline {
    Scene base;
    double fps = 30;
    int fpsNum = 0, fpsDen = 1;  // the exact rate as loaded (30000/1001); 0 = write fps as a number
    int frames = 90;
    std::vector<EditTrack> tracks;
    std::string source;         // the file's text ("" for a new timeline): what saves patch
    bool lengthEdited = false;  // fps or frames changed since the text was read
    std::string home;           // the file the text lives in (its scene: and audio: are relative to it); "" = none
    uint64_t version = 0;       // which edit this is (the session numbers them; undo returns to one)

    /// `source` is the text tl was loaded from: its formula and audio tracks are kept as written.
    /// Without it (a timeline built in memory) a timeline with formula, `add` or audio tracks or
    /// a soundtrack throws InputError: there is no text to keep them in.
    static EditTimeline fromTimeline(const Timeline& tl, std::string source = "");
    /// A scene file opened in the studio: no tracks yet, `frames` long.
    static EditTimeline fromScene(const Scene& s, double fps = 30, int frames = 90);

    /// The timeline as YAML in the documented format.
    std::string toYaml() const;

    /// Sets (or replaces) a key at `frame` on each path, creating tracks as needed. Values are
    /// YAML text as --set takes them ("[0, 0, 3, 0]", "0.5", "hybrid"); enum keys always step.
    /// Throws InputError (located at "studio") for an unknown path or a bad value.
    /// Keys on driven tracks are skipped (their paths are returned). With `before` (the scene
    /// at a frame before this edit), a track that this call creates also gets a key at every
    /// frame that already held one, with the value it had there: nothing keyed earlier moves.
    std::vector<std::string> setKeys(double frame, const std::vector<std::pair<std::string, std::string>>& values,
                                     Interp interp, const std::function<Scene(double)>& before = {});
    /// Removes every key at `frame` (tracks left without keys go too); false if there was none.
    bool deleteKeys(double frame);
    /// Moves every key at `from` to `to`; throws InputError if a key already sits at `to`.
    bool moveKeys(double from, double to);
    /// The frames that hold at least one key, ascending.
    std::vector<double> keyFrames() const;
};

/// A track's keys as YAML block-sequence lines, `indent` spaces in: one flow map a key.
std::string trackKeysYaml(const EditTrack& t, int indent);

/// applyOverride() of "key=value" given as line `line` of a request body: errors are located at
/// "request:LINE:COLUMN" (the column counts in that line), not at a --set option.
void applyRequestLine(SceneDoc& doc, const std::string& key, const std::string& value, int line);

/// Loads text with loadTimelineText() and checks every frame. `home` is where the text lives
/// (its `scene:` and `audio:` are relative to its folder; "" = `name`); errors name `name`.
Timeline compileTimeline(const std::string& yaml, const std::string& name, const std::string& home = "");

/// Interp from its YAML name; throws InputError for an unknown one.
Interp parseInterpName(const std::string& name);

}  // namespace j4d::studio
