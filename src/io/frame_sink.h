#pragma once
// Where an animation's frames go: an image sequence (one file per frame, named by a printf
// pattern such as frames/frame_%05d.png) or a video. Frames are handed over in order.

#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/video.h"

namespace j4d {

class FrameSink {
  public:
    virtual ~FrameSink() = default;
    /// Stores frame `index` of the animation.
    virtual void write(int index, const Image& img) = 0;
    /// Completes the output (video: flush and trailer). Safe to call once after the last write.
    virtual void finish() {}
};

/// Expands a printf-style frame pattern ("%05d", "%d"); throws RuntimeError if there is none.
std::string framePath(const std::string& pattern, int index);
/// True if the pattern has exactly one integer conversion.
bool isFramePattern(const std::string& pattern);

class ImageSequenceSink : public FrameSink {
  public:
    explicit ImageSequenceSink(std::string pattern) : m_pattern(std::move(pattern)) {}
    void write(int index, const Image& img) override;

  private:
    std::string m_pattern;
};

class VideoSink : public FrameSink {
  public:
    /// keepPattern: if not empty, every frame is also written there as an image.
    VideoSink(const std::string& path, int width, int height, const VideoOptions& options,
              std::string keepPattern = {});
    void write(int index, const Image& img) override;
    /// Encodes an already kept frame (8-bit sRGB RGB) without writing it again.
    void writeRgb(const uint8_t* rgb);
    void finish() override;
    int64_t framesWritten() const { return m_writer.framesWritten(); }

  private:
    VideoWriter m_writer;
    std::string m_keep;
    std::vector<unsigned char> m_rgb;
};

}  // namespace j4d
