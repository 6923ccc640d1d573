#include "io/frame_sink.h"

#include <filesystem>
#include <fmt/format.h>

#include "core/error.h"
#include "io/image_io.h"

namespace j4d {

static void ensureParent(const std::string& path) {
    auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
}

void ImageSequenceSink::write(int index, const Image& img) {
    writeImage(img, m_pattern.path(index));
}

VideoSink::VideoSink(const std::string& path, int width, int height, const VideoOptions& options,
                     std::string keepPattern)
    : m_width(width),
      m_height(height),
      m_writer((ensureParent(path), path), width, height, options),
      m_keep(std::move(keepPattern)) {}

void VideoSink::write(int index, const Image& img) {
    if (img.width != m_width || img.height != m_height)
        throw RuntimeError(fmt::format("frame {} is {}x{}, the video {}x{}: a video has one frame size", index,
                                       img.width, img.height, m_width, m_height));
    if (!m_keep.empty()) {
        // The video takes the kept frame's own bytes, so that a run resumed from kept frames
        // encodes what an uninterrupted one does (a kept PNG holds only the 8-bit sRGB).
        writeImage(img, framePath(m_keep, index));
        toSrgb8(img, m_rgb);
        m_writer.write(m_rgb.data());
    } else if (m_writer.takesDeepFrames()) {
        toSrgb16(img, m_rgb16);
        m_writer.write16(m_rgb16.data());
    } else {
        toSrgb8(img, m_rgb);
        m_writer.write(m_rgb.data());
    }
}

void VideoSink::writeExisting(int index, const std::vector<uint8_t>& rgb) {
    if (rgb.size() != size_t(m_width) * m_height * 3)
        throw RuntimeError(fmt::format("kept frame {} has another size than the video", index));
    m_writer.write(rgb.data());
}

void VideoSink::writeRgb(const uint8_t* rgb) {
    m_writer.write(rgb);
}

void VideoSink::finish() {
    m_writer.finish();
}

}  // namespace j4d
