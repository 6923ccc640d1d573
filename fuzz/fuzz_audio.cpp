// libFuzzer target: arbitrary bytes as a soundtrack file (`audio:` in a timeline), decoded by
// libjulia4d_av.so as julia4d decodes one: decodeAudioMono, then the band envelopes a timeline's
// audio tracks follow, and probeAudio. The first byte picks the file's extension (FFmpeg probes
// the content, the name is a hint). Only RuntimeError (a file that does not decode) is expected.

#include <cstdio>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "fuzz_common.h"
#include "io/audio_decode.h"
#include "timeline/audio_track.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace j4d;
    if (size < 1) return -1;
    static const char* const EXT[] = {".wav", ".flac", ".mp3", ".ogg", ".opus", ".m4a", ".aiff", ".mka"};
    const std::string path =
        "/tmp/julia4d-fuzz-audio-" + std::to_string(::getpid()) + EXT[data[0] % (sizeof EXT / sizeof *EXT)];
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        if (!f) return 0;
        std::fwrite(data + 1, 1, size - 1, f);
        std::fclose(f);
    }
    try {
        AudioClip clip = decodeAudioMono(path);
        if (clip.rate > 0 && !clip.samples.empty()) {
            // Bands as a timeline's audio tracks have them: below the file's Nyquist frequency.
            std::vector<AudioBand> bands(2);
            bands[0].lo = clip.rate * 0.001, bands[0].hi = clip.rate * 0.01;
            bands[1].lo = clip.rate * 0.1, bands[1].hi = clip.rate * 0.5;
            (void)bandEnvelopes(clip, 30, 64, bands);
        }
    } catch (const RuntimeError&) {
    }
    try {
        (void)probeAudio(path);
    } catch (const RuntimeError&) {
    }
    std::remove(path.c_str());
    return 0;
}
