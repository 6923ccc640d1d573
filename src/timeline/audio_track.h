#pragma once
// Audio-reactive tracks: band envelopes of the soundtrack, one value per frame.
//
// For frame f (time f / fps) a Hann window of about 46 ms (a power of two of samples: 2048 at
// 44.1 or 48 kHz) centred on that time is transformed (a radix-2 FFT in plain C++, so every
// machine computes the same bits); the band's level is the square root of the summed power of
// the bins whose centre lies in [lo, hi] Hz (the nearest bin when none does). The level is
// smoothed frame by frame with attack and release times (seconds for a step up, or down, to go
// 90% of the way), then divided by its peak over the whole song; a band whose peak is below
// 1/20 of the song's loudest full-spectrum level (-26 dB) is divided by that instead, so a band
// with little in it stays low rather than amplifying leakage and clicks. Each frame's value therefore
// depends only on the audio and the frame rate, never on which frames are rendered.

#include <functional>
#include <string>
#include <vector>

#include "core/audio.h"

namespace j4d {

struct AudioBand {
    double lo = 0, hi = 0;  // Hz
    double attack = 0.01;   // seconds for a rise to reach 90%
    double release = 0.2;   // seconds for a fall to go 90% of the way down
};

/// The envelopes, in [0, 1], of each band at frames 0 .. frames-1 (time f / fps); frames past
/// the end of the song are 0. The whole song is analysed (for the normalisation) even when
/// `frames` covers less of it.
std::vector<std::vector<double>> bandEnvelopes(const AudioClip& clip, double fps, int frames,
                                               const std::vector<AudioBand>& bands);

/// Samples per analysis window at a sample rate (a power of two, about 46 ms).
int analysisWindow(int rate);

/// What the timeline loader decodes `audio: FILE` with, passed in by its caller (the program and
/// the studio pass io/audio_decode.h's decodeAudioMono). It throws RuntimeError when a file
/// cannot be read.
using AudioDecoder = std::function<AudioClip(const std::string& path)>;

}  // namespace j4d
