// julia4d probe: what a video holds.

#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/audio_decode.h"
#include "io/frame_sequence.h"
#include "io/image_io.h"
#include "io/video.h"
#include "pipeline/animation.h"
#include "render/renderer.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;

int probeCommand(const std::string& video) {
    if (!std::filesystem::exists(video)) throw InputError({video, 0, 0}, "", "no such file");
    VideoInfo v = readVideo(video);
    std::cout << fmt::format(
        "file: {}\ncodec: {}\nwidth: {}\nheight: {}\nframes: {}\nfps: {}/{}\nduration: {}\n"
        "pix_fmt: {}\ncolor_primaries: {}\ncolor_transfer: {}\ncolor_space: {}\ncolor_range: {}\n"
        "title: \"{}\"\ncomment: \"{}\"\n",
        video, v.codec, v.width, v.height, v.frames, v.fpsNum, v.fpsDen, v.duration, v.pixFmt, v.colorPrimaries,
        v.colorTransfer, v.colorSpace, v.colorRange, v.title, v.comment);
    AudioStreamInfo au = probeAudio(video);
    if (au.present)
        std::cout << fmt::format(
            "audio_codec: {}\naudio_rate: {}\naudio_channels: {}\naudio_start: {}\naudio_duration: {}\n", au.codec,
            au.rate, au.channels, au.firstSampleTime, au.duration());
    return 0;
}

}  // namespace j4d::cli
