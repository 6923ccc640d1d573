#pragma once
// What libjulia4d_av.so implements, gathered into its table by io/av_module.cpp. Private to the
// module: the executable reaches these only through detail::avModule() (io/av_module.h).

#include "io/av_module.h"

namespace j4d::detail {

VideoOptionProblem avCheckVideoOptions(const std::string& path, const VideoOptions& options);
std::unique_ptr<VideoEncoder> avOpenVideo(const std::string& path, int width, int height, const VideoOptions& options);
VideoInfo avReadVideo(const std::string& path, const VideoFrameFn& onFrame);
AudioClip avDecodeAudioMono(const std::string& path);
AudioStreamInfo avProbeAudio(const std::string& path);

}  // namespace j4d::detail
