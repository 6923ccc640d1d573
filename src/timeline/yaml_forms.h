#pragma once
// The map forms of a track (issue 14), parsed for yaml_timeline.cpp:
//   key: {expr: "20*sin(2*pi*t/8)"}                      the value is a formula
//   key: {audio: {band: [50, 200], attack: 0.05, release: 0.3, range: [0, 0.3]}}
//   key: {keys: [ {time: 0, value: 1}, ... ], add: "0.02*sin(2*pi*t)"}
// `add` may accompany any of the three. Vector keys take a list of formulas, one per component.

#include <string>
#include <yaml-cpp/yaml.h>

#include "timeline/timeline.h"

namespace j4d::detail {

struct TrackFormContext {
    std::string file;
    const std::string* text = nullptr;  // the timeline's YAML source, for columns inside scalars
    int audioRate = 0;                  // the soundtrack's sample rate; 0 = no `audio:`
};

/// Fills t's formula or audio fields from a map-form track. Returns the `keys:` list for the
/// caller's key parser, or an undefined node when the track has no keys. Throws InputError.
YAML::Node parseTrackForm(Track& t, const YAML::Node& map, const TrackFormContext& ctx);

/// Where character `offset` of a scalar's value sits in the source (quotes and escapes counted).
SourceLoc scalarCharLoc(const std::string& file, const std::string* text, const YAML::Node& n, int offset);

}  // namespace j4d::detail
