#include "io/frame_sink.h"

#include <filesystem>
#include <regex>

#include "core/error.h"
#include "io/image_io.h"

namespace j4d {

static const std::regex FRAME_CONV(R"(%(0?)(\d*)d)");

bool isFramePattern(const std::string& pattern) {
    auto begin = std::sregex_iterator(pattern.begin(), pattern.end(), FRAME_CONV);
    return std::distance(begin, std::sregex_iterator()) == 1;
}

std::string framePath(const std::string& pattern, int index) {
    std::smatch m;
    if (!isFramePattern(pattern) || !std::regex_search(pattern, m, FRAME_CONV))
        throw RuntimeError("\"" + pattern + "\" has no frame number (write it like frames/frame_%05d.png)");
    std::string num = std::to_string(index);
    size_t width = m[2].length() ? size_t(std::stoi(m[2])) : 0;
    if (num.size() < width) num = std::string(width - num.size(), m[1].length() ? '0' : ' ') + num;
    return m.prefix().str() + num + m.suffix().str();
}

static void ensureParent(const std::string& path) {
    auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
}

void ImageSequenceSink::write(int index, const Image& img) {
    std::string path = framePath(m_pattern, index);
    ensureParent(path);
    writeImage(img, path);
}

VideoSink::VideoSink(const std::string& path, int width, int height, const VideoOptions& options,
                     std::string keepPattern)
    : m_writer((ensureParent(path), path), width, height, options), m_keep(std::move(keepPattern)) {}

void VideoSink::write(int index, const Image& img) {
    if (!m_keep.empty()) {
        std::string p = framePath(m_keep, index);
        ensureParent(p);
        writeImage(img, p);
    }
    toSrgb8(img, m_rgb);
    m_writer.write(m_rgb.data());
}

void VideoSink::writeRgb(const uint8_t* rgb) {
    m_writer.write(rgb);
}

void VideoSink::finish() {
    m_writer.finish();
}

}  // namespace j4d
