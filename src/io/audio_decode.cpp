#include "io/audio_decode.h"

#include "io/av_module.h"

namespace j4d {

// Decoded by FFmpeg in libjulia4d_av.so (io/av_audio_decode.cpp).
AudioClip decodeAudioMono(const std::string& path) {
    return detail::avModule().decodeAudioMono(path);
}

AudioStreamInfo probeAudio(const std::string& path) {
    return detail::avModule().probeAudio(path);
}

}  // namespace j4d
