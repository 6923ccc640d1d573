#pragma once
// Still images encoded in memory: the studio's live view, and what writeImage puts in a .png.

#include <vector>

#include "core/image.h"

namespace j4d {

/// How a PNG's rows are compressed.
struct PngCompression {
    /// What writeImage() compresses a .png file with: deflate's run-length strategy over rows
    /// filtered by Up. On rendered frames, whose dither defeats deflate's search for matches, it
    /// takes a third of the time of zlib level 3 with libpng's adaptive filters and gives 7-10%
    /// smaller files (docs/performance.md, "PNG writing").
    static constexpr PngCompression file() { return {true, 1}; }
    /// zlib's `level` (0-9) with libpng's adaptive filters; 0 stores the rows unfiltered (the
    /// studio's live view on loopback).
    static constexpr PngCompression zlib(int level) { return {false, level}; }

    bool runLength;  // file(): the run-length strategy over Up-filtered rows
    int level;       // zlib's level
};

/// The image as an 8-bit sRGB RGB PNG, the same pixels writeImage() puts in a .png file.
std::vector<unsigned char> encodePng(const Image& img, PngCompression compression = PngCompression::file());

}  // namespace j4d
