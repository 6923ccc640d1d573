#pragma once
// Where an animation's frames go: an image sequence (one file per frame, named by a printf
// pattern such as frames/frame_%05d.png, io/frame_sequence.h) or a video. Frames are handed
// over in order.

#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/frame_sequence.h"
#include "io/video.h"

namespace j4d {

class FrameSink {
  public:
    virtual ~FrameSink() = default;
    /// Stores frame `index` of the animation.
    virtual void write(int index, const Image& img) = 0;
    /// Frame `index` is already on disk as 8-bit sRGB RGB (a resumed frame): a sequence has
    /// nothing to do, a video encodes it.
    virtual void writeExisting(int index, const std::vector<uint8_t>& rgb) = 0;
    /// True if writeExisting() needs the pixels (otherwise a resumed frame is only checked).
    virtual bool needsExistingPixels() const { return false; }
    /// Completes the output (video: flush and trailer). Safe to call once after the last write.
    virtual void finish() {}
};

class ImageSequenceSink : public FrameSink {
  public:
    explicit ImageSequenceSink(std::string pattern) : m_pattern(FramePattern::parse(pattern)) {}
    void write(int index, const Image& img) override;
    void writeExisting(int, const std::vector<uint8_t>&) override {}

  private:
    FramePattern m_pattern;
};

class VideoSink : public FrameSink {
  public:
    /// keepPattern: if not empty, every frame is also written there as an image.
    VideoSink(const std::string& path, int width, int height, const VideoOptions& options,
              std::string keepPattern = {});
    void write(int index, const Image& img) override;
    void writeExisting(int index, const std::vector<uint8_t>& rgb) override;
    bool needsExistingPixels() const override { return true; }
    /// Encodes 8-bit sRGB RGB of the video's size.
    void writeRgb(const uint8_t* rgb);
    void finish() override;
    int64_t framesWritten() const { return m_writer.framesWritten(); }

  private:
    int m_width, m_height;
    VideoWriter m_writer;
    std::string m_keep;
    std::vector<unsigned char> m_rgb;
    std::vector<uint16_t> m_rgb16;  // for YUV streams, which dither after their own conversion
};

}  // namespace j4d
