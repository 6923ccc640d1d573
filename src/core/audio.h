#pragma once
// Decoded audio as plain data, shared by the decoder (io) and the analysis (timeline).

#include <vector>

namespace j4d {

/// Mono samples at the file's own rate (channels averaged), nominally in [-1, 1].
struct AudioClip {
    int rate = 0;                // samples per second
    std::vector<float> samples;  // the first sample is at time 0

    double duration() const { return rate > 0 ? double(samples.size()) / rate : 0.0; }
};

}  // namespace j4d
