#pragma once
// Image sequences on disk: a printf-style pattern names each frame ("frames/f_%05d.png": the
// number padded with zeros to 5 digits; "%d" unpadded; "%5d" padded with spaces).
//
// Bounds, so that no pattern or folder makes the work unbounded: the padding is at most
// MAX_FRAME_PAD digits, frame numbers run 0..MAX_FRAME_NUMBER, and a sequence spans at most
// MAX_FRAMES numbers (first to last) (core/frame_limits.h).

#include <string>
#include <vector>

#include "core/frame_limits.h"

namespace j4d {

inline constexpr int MAX_FRAME_PAD = 9;

/// A parsed frame pattern: prefix + number (padded to `width` with `fill`) + suffix.
struct FramePattern {
    std::string prefix, suffix;
    int width = 0;
    char fill = '0';

    /// Parses `pattern`; throws RuntimeError with a one-line reason when it has no or several
    /// conversions, or a padding above MAX_FRAME_PAD.
    static FramePattern parse(const std::string& pattern);
    /// The file name of frame `index`; throws RuntimeError outside 0..MAX_FRAME_NUMBER.
    std::string path(int index) const;
    /// The frame number if `fileName` is exactly how this pattern spells one, else -1. The
    /// prefix's folder is not part of the comparison: pass a name relative to the same folder.
    int match(const std::string& fileName) const;
};

/// True if the pattern has exactly one integer conversion ("%d", "%05d", "%5d").
bool isFramePattern(const std::string& pattern);

/// Expands the frame pattern (FramePattern::parse(pattern).path(index)).
std::string framePath(const std::string& pattern, int index);

/// The frame numbers of the files in the pattern's folder that it names (sorted). Temporaries
/// (names starting with '.') are never frames. Throws RuntimeError when a matching number is
/// above MAX_FRAME_NUMBER.
std::vector<int> scanSequence(const std::string& pattern);

}  // namespace j4d
