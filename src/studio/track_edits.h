#pragma once
// The edits the graph editor and the track list make on one track of the timeline: a key moved
// in time and value, its interpolation and bezier controls changed, a formula set (its syntax
// error located at its column), a track removed. The key registry as JSON for the look panel.

#include <optional>
#include <string>
#include <vector>

#include "math/interp.h"
#include "studio/edit_timeline.h"

namespace j4d::studio {

/// What changes on one key; unset fields stay.
struct KeyChange {
    std::optional<double> frame;              // move it there
    std::optional<std::vector<double>> value;  // the whole value (every component)
    std::optional<Interp> interp;
    std::optional<std::vector<double>> in, out;  // bezier controls; an empty vector = the default
    bool remove = false;                         // delete the key (alone: nothing else may change)
};

/// Changes the key at `frame` of the track `path`. Throws InputError (located at "studio") when
/// there is no such key or track, the track is a choice (only its frame moves), a value has the
/// wrong width, or the new frame holds another key of the track. Removing a track's last key
/// removes the track (the key goes back to the base scene's value).
void editKey(EditTimeline& e, const std::string& path, double frame, const KeyChange& change);

/// What changes on an audio track; unset fields stay.
struct AudioChange {
    std::optional<std::vector<double>> band;    // [low, high] in Hz
    std::optional<double> attack, release;      // seconds
    std::optional<std::vector<double>> lo, hi;  // what the band's 0 and 1 map to (every component)
};

/// Changes the audio track `path`: its band, attack, release and range. Throws InputError when
/// it is not an audio track or a value has the wrong width; the loader (the session's
/// recompile) judges the rest as it judges a file: the band under the soundtrack's Nyquist
/// frequency, the seconds in [0, 60].
void editAudio(EditTimeline& e, const std::string& path, const AudioChange& change);

/// A formula's syntax error: `component` is the formula's index (0 for a number), `column` the
/// 1-based character of the bad token in it.
struct FormulaError : std::runtime_error {
    FormulaError(int index, int at, const std::string& message)
        : std::runtime_error(message), component(index), column(at) {}
    int component, column;
};

/// Makes `path` a formula track (form "expr": its keys go) or sets the formulas added to it
/// (form "add"; an empty list removes them). One formula per component of the key. Throws
/// FormulaError for a syntax error, InputError for a wrong count or an unknown key.
void setFormulas(EditTimeline& e, const std::string& path, const std::string& form,
                 const std::vector<std::string>& formulas);

/// Removes the track of `path`; false if there is none.
bool removeTrack(EditTimeline& e, const std::string& path);

/// Every scene key of the registry (`julia4d keys`): path, section, kind, component names or
/// choices, meaning, default and the interval validation enforces, as a JSON array.
std::string registryJson();

}  // namespace j4d::studio
