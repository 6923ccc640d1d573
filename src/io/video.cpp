#include "io/video.h"

#include <algorithm>
#include <filesystem>

#include "io/av_module.h"
#include "io/image_io.h"
#include "io/temp_file.h"

namespace j4d {

// What libjulia4d_av.so calls back in the executable (`nm -D --undefined-only`). Naming them here
// links them into every executable that can load the module, whatever else it uses.
[[gnu::used]] static const void* const AV_MODULE_CALLBACKS[] = {
    reinterpret_cast<const void*>(&isVideoPath),
    reinterpret_cast<const void*>(&tempSibling),  // and ScopedTemporary, in the same file
    reinterpret_cast<const void*>(&commitTemporary),
    reinterpret_cast<const void*>(&syncFile),
    reinterpret_cast<const void*>(&soundtrackCodec),
    reinterpret_cast<const void*>(&soundtrackEncoders),
    reinterpret_cast<const void*>(&soundtrackCodecProblem),
};

// The encoding and decoding are FFmpeg's, in libjulia4d_av.so (io/av_video.cpp).
const detail::AvModule& detail::avModule() {
    static const auto& table =
        reinterpret_cast<const AvModule&>(loadModule(AV_MODULE_FILE, AV_MODULE_ENTRY, "video and sound (FFmpeg)"));
    return table;
}

void requireVideoModule() {
    detail::avModule();
}

bool isVideoPath(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return std::find(VIDEO_EXTENSIONS.begin(), VIDEO_EXTENSIONS.end(), e) != VIDEO_EXTENSIONS.end();
}

VideoOptionProblem checkVideoOptions(const std::string& path, const VideoOptions& options) {
    return detail::avModule().checkVideoOptions(path, options);
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, const VideoOptions& options)
    : m(detail::avModule().openVideo(path, width, height, options)) {}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const uint8_t* rgb) {
    m->write(rgb);
}
void VideoWriter::write16(const uint16_t* rgb) {
    m->write16(rgb);
}
bool VideoWriter::takesDeepFrames() const {
    return m->takesDeepFrames();
}
void VideoWriter::finish() {
    m->finish();
}
int64_t VideoWriter::framesWritten() const {
    return m->framesWritten();
}
int VideoWriter::encodedWidth() const {
    return m->encodedWidth();
}
int VideoWriter::encodedHeight() const {
    return m->encodedHeight();
}
std::string VideoWriter::codecName() const {
    return m->codecName();
}

VideoInfo readVideo(const std::string& path, const std::function<void(int64_t, const uint8_t*, int, int)>& onFrame) {
    return detail::avModule().readVideo(path, onFrame);
}

}  // namespace j4d
