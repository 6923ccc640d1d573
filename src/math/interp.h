#pragma once
// Keyframe interpolation. Times are in frames; values are small vectors of doubles.
//
//   step    holds the segment's first value until the next key
//   linear  straight line between the two keys
//   smooth  Catmull-Rom: a cubic through every key with tangent (v[i+1] - v[i-1]) / (t[i+1] - t[i-1]);
//           at the first and last key the tangent is half the adjacent secant ("clamped" ends,
//           as if the end key were doubled)
//   ease    cubic ease in and out: 3u^2 - 2u^3, zero velocity at both keys
//   bezier  cubic Bezier in value, u linear in time, with control values `out` (after the first
//           key) and `in` (before the second); missing controls sit a third of the way along
// Before the first key and after the last the value holds.

#include <vector>

namespace j4d {

enum class Interp { Step, Linear, Smooth, Ease, Bezier };

struct Keyframe {
    double time = 0;  // in frames
    std::vector<double> value;
    Interp interp = Interp::Smooth;  // how the segment that starts here is interpolated
    std::vector<double> out;         // bezier: control value after this key (empty = default)
    std::vector<double> in;          // bezier: control value before this key (empty = default)
};

/// Value of a track at time t (frames). Keys must be sorted by time, all values the same width.
std::vector<double> interpolate(const std::vector<Keyframe>& keys, double t);

/// Index of the key whose segment contains t, or -1 before the first key.
int segmentAt(const std::vector<Keyframe>& keys, double t);

const char* toString(Interp i);

}  // namespace j4d
