#pragma once
// A rendered frame: linear RGBA plus the depth buffer, row-major with row 0 at the top, and
// optionally more float channels per pixel (the compositing passes: normal, position, ...).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/huge_pages.h"

namespace j4d {

using FloatBuffer = std::vector<float, HugePageAllocator<float>>;
/// A byte a pixel (the depth pass's cut codes, the refinement marks), left unwritten by resize()
/// as FloatBuffer's floats are: the passes write every pixel's byte themselves.
using ByteBuffer = std::vector<uint8_t, HugePageAllocator<uint8_t>>;

struct Image {
    int width = 0;
    int height = 0;
    FloatBuffer rgba;   // 4 floats per pixel, linear RGB, alpha 1 where the ray hit
    FloatBuffer depth;  // ray parameter t of the hit (the nearest sample's); +inf where every ray missed
    std::vector<std::string> auxNames;  // names of the extra channels (EXR style: "N.x", "diffuse.R")
    FloatBuffer aux;                    // auxNames.size() floats per pixel

    Image() = default;
    Image(int w, int h) { reset(w, h); }

    /// Resizes and clears (black, no hits, no extra channels), reusing the memory it already has.
    void reset(int w, int h) {
        width = w;
        height = h;
        rgba.assign(size_t(w) * h * 4, 0.0f);
        depth.assign(size_t(w) * h, std::numeric_limits<float>::infinity());
        auxNames.clear();
        aux.clear();
    }
    /// Resizes without clearing, for a renderer that writes every pixel itself.
    void resize(int w, int h) {
        width = w;
        height = h;
        rgba.resize(size_t(w) * h * 4);
        depth.resize(size_t(w) * h);
        aux.resize(size_t(w) * h * auxNames.size());
    }
    /// Sets the extra channels (none: an empty list) and sizes their storage, without clearing.
    void setAux(const std::vector<std::string>& names) {
        if (names != auxNames) auxNames = names;
        aux.resize(size_t(width) * height * auxNames.size());
    }
    size_t auxChannels() const { return auxNames.size(); }
    float* auxPixel(int x, int y) { return aux.data() + index(x, y) * auxNames.size(); }

    size_t index(int x, int y) const { return size_t(y) * width + x; }
    float* pixel(int x, int y) { return &rgba[index(x, y) * 4]; }
    const float* pixel(int x, int y) const { return &rgba[index(x, y) * 4]; }
};

/// 8-bit sRGB (RGB, 3 bytes a pixel) from the linear colour, as written to PNG and fed to video.
/// Dithered: triangular noise of 1 LSB amplitude (the difference of two uniforms in [0, 1) LSB)
/// is added to the encoded value before rounding, from a hash of (x, y, channel) only, so
/// smooth gradients and fog do not band, every run gives the same bytes and a still camera a
/// still picture. Exact black (<= 0) and white (>= 1) stay exact. dither = false rounds.
std::vector<unsigned char> toSrgb8(const Image& img, bool dither = true);
/// The same into a buffer the caller keeps, so a frame loop does not fault in fresh pages.
void toSrgb8(const Image& img, std::vector<unsigned char>& out, bool dither = true);
/// Row y of toSrgb8's bytes (3 x width) into `out`: a writer that takes rows (PNG) needs no
/// whole-frame copy.
void toSrgb8Row(const Image& img, int y, unsigned char* out, bool dither = true);

/// 16-bit sRGB (RGB, 3 words a pixel), not dithered: 65535 x the curve, within 0.005 of an 8-bit
/// step. For video, which dithers after its own conversion to YUV (io/av_dither.h).
void toSrgb16(const Image& img, std::vector<uint16_t>& out);

/// One 16-bit word as toSrgb16 makes it, for linear value v: the reference toSrgb16's SIMD rows
/// are checked against (for the tests).
uint16_t srgb16(float v);

/// The dither toSrgb8 adds to channel c of pixel (x, y), in LSB: triangular on (-1, 1).
float ditherOffset(int x, int y, int c);

/// One dithered byte as toSrgb8 makes it, for linear value v of channel c of pixel (x, y), one
/// value at a time: the reference toSrgb8's SIMD rows are checked against (for the tests).
unsigned char ditheredSrgb8(float v, int x, int y, int c);

/// Self-check of the lookup table toSrgb8 uses against the exact curve (for the tests).
bool srgbTableMatchesCurve();

}  // namespace j4d
