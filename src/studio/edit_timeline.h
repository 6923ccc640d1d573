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
    // numbers so that saving can write them: a formula track has no keys.
    std::vector<std::string> expr;  // one formula per component: the value is the formula
    std::vector<std::string> add;   // formulas added to the value of any form
    bool isAudio = false;           // the value follows a band of the soundtrack
    AudioBand band;
    std::vector<double> audioLo, audioHi;  // the range the band's 0..1 maps to
    bool edited = false;  // changed since the text was read: written afresh on save (else kept as written)

    /// Keys can be set on it (not a formula or audio track); the graph editor edits them.
    bool keyed() const { return expr.empty() && !isAudio; }
    /// A formula, audio envelope or `add` drives it: "Add key" skips it (the value shown is
    /// not a key's value), Delete and Move leave its keys alone.
    bool driven() const { return !keyed() || !add.empty(); }
};

struct EditTimeline {
    Scene base;
    double fps = 30;
    int fpsNum = 0, fpsDen = 1;  // the exact rate as loaded (30000/1001); 0 = write fps as a number
    int frames = 90;
    std::vector<EditTrack> tracks;
    std::string audio;          // the soundtrack (`audio:`), an absolute path; "" = none
    std::string source;         // the file's text ("" for a new timeline): what saves patch
    bool lengthEdited = false;  // fps or frames changed since the text was read
    std::string home;           // the file the text lives in (its scene: and audio: are relative to it); "" = none
    uint64_t version = 0;       // which edit this is (the session numbers them; undo returns to one)

    /// Every track form and the soundtrack are kept (formula text as written). `source` is the
    /// text tl was loaded from: saves patch it, so its comments and layout survive.
    static EditTimeline fromTimeline(const Timeline& tl, std::string source = "");
    /// A scene file opened in the studio: no tracks yet, `frames` long.
    static EditTimeline fromScene(const Scene& s, double fps = 30, int frames = 90);

    /// The timeline as YAML: `source` patched (studio/source_patch.h), or for a new timeline the
    /// documented format, where `audioAs` is written as `audio:` (the soundtrack's path relative
    /// to where the file goes; "" = the absolute `audio`).
    std::string toYaml(const std::string& audioAs = "") const;

    /// Sets (or replaces) a key at `frame` on each path, creating tracks as needed. Values are
    /// YAML text as --set takes them ("[0, 0, 3, 0]", "0.5", "hybrid"); enum keys always step.
    /// Throws InputError (located at "studio") for an unknown path or a bad value.
    /// Keys on driven tracks are skipped (their paths are returned). With `before` (the scene
    /// at a frame before this edit), a track that this call creates also gets a key at every
    /// frame that already held one, with the value it had there: nothing keyed earlier moves.
    std::vector<std::string> setKeys(double frame, const std::vector<std::pair<std::string, std::string>>& values,
                                     Interp interp, const std::function<Scene(double)>& before = {});
    /// Removes every key at `frame` (keyed tracks left without keys go too; driven ones are left
    /// alone); false if there was none.
    bool deleteKeys(double frame);
    /// Moves every key at `from` to `to`; throws InputError if a key already sits at `to`.
    bool moveKeys(double from, double to);
    /// The frames that hold at least one key, ascending.
    std::vector<double> keyFrames() const;
};

/// A track's keys as YAML block-sequence lines, `indent` spaces in: one flow map a key.
std::string trackKeysYaml(const EditTrack& t, int indent);
/// A whole track in any form as the YAML entry `name:` (its key as the file spells it),
/// `indent` spaces in: keys as a block sequence, formula and audio tracks as one flow map.
std::string trackYaml(const EditTrack& t, const std::string& name, int indent);
/// A file name or formula as a YAML scalar: plain when it is a plain path, double-quoted otherwise.
std::string yamlPathText(const std::string& s);
/// A string as a YAML double-quoted scalar.
std::string yamlQuoted(const std::string& s);

/// applyOverride() of "key=value" given as line `line` of a request body: errors are located at
/// "request:LINE:COLUMN" (the column counts in that line), not at a --set option.
void applyRequestLine(SceneDoc& doc, const std::string& key, const std::string& value, int line);

/// Loads text with loadTimelineText() and checks every frame. `home` is where the text lives
/// (its `scene:` and `audio:` are relative to its folder; "" = `name`); errors name `name`.
Timeline compileTimeline(const std::string& yaml, const std::string& name, const std::string& home = "");

/// Interp from its YAML name; throws InputError for an unknown one.
Interp parseInterpName(const std::string& name);

}  // namespace j4d::studio
