// libjulia4d_av.so: the RGB to YUV conversion and dither of 8-bit video (io/av_dither.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it): the luma
// rows and the 4:2:0 chroma rows in SIMD packets, with the scalar code's operations in its order
// (no fused multiply-adds), so every instruction set gives the scalar code's bytes.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "io/av_dither.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "io/av_dither.h"

#include <algorithm>
#include <cmath>

#ifndef J4D_AV_DITHER_ONCE  // this part once, not per instruction set
#define J4D_AV_DITHER_ONCE
namespace j4d::detail {
namespace {
constexpr float KR = 0.2126f, KB = 0.0722f, KG = 1.0f - KR - KB;  // BT.709
constexpr float CB = 0.5f / (1.0f - KB), CR = 0.5f / (1.0f - KR);
}  // namespace
}  // namespace j4d::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace j4d::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

/// Luma of one row (s: width pixels of 16-bit RGB, n: its noise) for x in [0, done), returned.
int LumaRow(const uint16_t* s, const float* n, int width, float ys, float lo, float yMax, uint8_t* o) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::RebindToUnsigned<decltype(df)> du;
    const hn::Rebind<uint16_t, decltype(df)> d16;
    const hn::Rebind<uint8_t, decltype(df)> d8;
    const int N = int(hn::Lanes(df));
    const int done = width / N * N;
    const auto kr = hn::Set(df, KR), kg = hn::Set(df, KG), kb = hn::Set(df, KB), vys = hn::Set(df, ys);
    const auto vlo = hn::Set(df, lo);
    const auto loI = hn::Set(di, int32_t(lo)), maxI = hn::Set(di, int32_t(yMax));
    const auto zero = hn::Zero(du), white = hn::Set(du, 65535u);
    for (int x = 0; x < done; x += N) {
        hn::Vec<decltype(d16)> r16, g16, b16;
        hn::LoadInterleaved3(d16, s + size_t(x) * 3, r16, g16, b16);
        const auto r = hn::PromoteTo(du, r16), g = hn::PromoteTo(du, g16), b = hn::PromoteTo(du, b16);
        const auto rf = hn::ConvertTo(df, hn::BitCast(di, r)), gf = hn::ConvertTo(df, hn::BitCast(di, g)),
                   bf = hn::ConvertTo(df, hn::BitCast(di, b));
        const auto sum = hn::Add(hn::Add(hn::Mul(kr, rf), hn::Mul(kg, gf)), hn::Mul(kb, bf));
        const auto v = hn::Add(hn::Add(vlo, hn::Mul(vys, sum)), hn::LoadU(df, n + x));
        auto code = hn::Min(hn::Max(hn::ConvertTo(di, v), loI), maxI);  // int() truncates: v > 0
        code = hn::IfThenElse(hn::RebindMask(di, hn::Eq(hn::Or(hn::Or(r, g), b), zero)), loI, code);
        code = hn::IfThenElse(hn::RebindMask(di, hn::Eq(hn::And(hn::And(r, g), b), white)), maxI, code);
        hn::StoreU(hn::DemoteTo(d8, code), d8, o + x);
    }
    return done;
}

/// Cb and Cr of one row of 2x2 blocks (rows a and b of 16-bit RGB, 2 x chromaW pixels) for cx
/// in [0, done), returned; csInv is cs / 4.
int ChromaRow22(const uint16_t* a, const uint16_t* b, const float* nb, const float* nr, int chromaW, float csInv,
                float lo, float hi, uint8_t* b8, uint8_t* r8) {
#if HWY_TARGET == HWY_SCALAR
    (void)a, (void)b, (void)nb, (void)nr, (void)chromaW, (void)csInv, (void)lo, (void)hi, (void)b8, (void)r8;
    return 0;  // one lane holds no pair of pixels: the scalar code does it all
#else
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::RebindToUnsigned<decltype(df)> du;
    const hn::Repartition<uint16_t, decltype(df)> d16;  // two pixels a float lane
    const hn::Rebind<uint8_t, decltype(df)> d8;
    const int N = int(hn::Lanes(df));
    const int done = chromaW / N * N;
    const auto kr = hn::Set(df, KR), kg = hn::Set(df, KG), kb = hn::Set(df, KB), k = hn::Set(df, csInv);
    const auto cb = hn::Set(df, CB), cr = hn::Set(df, CR), mid = hn::Set(df, 128.0f);
    const auto loI = hn::Set(di, int32_t(lo)), hiI = hn::Set(di, int32_t(hi)), greyI = hn::Set(di, 128);
    const auto low = hn::Set(du, 0xffffu), both = hn::Set(du, 0xffffffffu);
    // Per block: the sum of its four samples of a channel (exact in float), and whether all four
    // pixels are grey.
    auto pairs = [&](hn::Vec<decltype(d16)> v) {
        const auto w = hn::BitCast(du, v);
        return hn::Add(hn::And(w, low), hn::ShiftRight<16>(w));
    };
    for (int cx = 0; cx < done; cx += N) {
        hn::Vec<decltype(d16)> ra, ga, ba, rb, gb, bb;
        hn::LoadInterleaved3(d16, a + size_t(cx) * 6, ra, ga, ba);
        hn::LoadInterleaved3(d16, b + size_t(cx) * 6, rb, gb, bb);
        const auto greyA = hn::VecFromMask(d16, hn::And(hn::Eq(ra, ga), hn::Eq(ga, ba)));
        const auto greyB = hn::VecFromMask(d16, hn::And(hn::Eq(rb, gb), hn::Eq(gb, bb)));
        const auto grey = hn::RebindMask(di, hn::Eq(hn::BitCast(du, hn::And(greyA, greyB)), both));
        const auto r = hn::ConvertTo(df, hn::BitCast(di, hn::Add(pairs(ra), pairs(rb))));
        const auto g = hn::ConvertTo(df, hn::BitCast(di, hn::Add(pairs(ga), pairs(gb))));
        const auto bl = hn::ConvertTo(df, hn::BitCast(di, hn::Add(pairs(ba), pairs(bb))));
        const auto luma = hn::Add(hn::Add(hn::Mul(kr, r), hn::Mul(kg, g)), hn::Mul(kb, bl));
        const auto vb = hn::Add(hn::Add(mid, hn::Mul(hn::Mul(k, hn::Sub(bl, luma)), cb)), hn::LoadU(df, nb + cx));
        const auto vr = hn::Add(hn::Add(mid, hn::Mul(hn::Mul(k, hn::Sub(r, luma)), cr)), hn::LoadU(df, nr + cx));
        const auto ib = hn::IfThenElse(grey, greyI, hn::Min(hn::Max(hn::ConvertTo(di, vb), loI), hiI));
        const auto ir = hn::IfThenElse(grey, greyI, hn::Min(hn::Max(hn::ConvertTo(di, vr), loI), hiI));
        hn::StoreU(hn::DemoteTo(d8, ib), d8, b8 + cx);
        hn::StoreU(hn::DemoteTo(d8, ir), d8, r8 + cx);
    }
    return done;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d::detail {

HWY_EXPORT(LumaRow);
HWY_EXPORT(ChromaRow22);

int32_t yuvDitherOffset(int x, int y, int plane) {
    // Two low-discrepancy patterns, so that neighbours differ more often than white noise lets
    // them (a flat row breaks into runs of 3 px, against 9 for white noise of the same spread):
    // Roberts' R2 sequence (golden ratios of the plane) and Jimenez's interleaved gradient noise,
    // each a fraction in 32-bit fixed point (overflow is the "mod 1"), shifted per plane.
    const uint32_t px = uint32_t(x), py = uint32_t(y), c = uint32_t(plane);
    const uint32_t r2 = (px + 17 * c) * 3242174889u + (py + 31 * c) * 2447445414u + 0x80000000u;
    const uint32_t inner = (px + 5 * c) * 288237660u + (py + 11 * c) * 25070368u;  // 0.06711056, 0.00583715
    const uint64_t ign = (uint64_t(inner) * 3472289u) & ((uint64_t(1) << 48) - 1);  // 52.9829189 x, mod 1
    return int32_t(r2 >> 16) + int32_t(ign >> 32) - 65536;
}

YuvDither::YuvDither(int width, int height, int log2W, int log2H, bool limited, double amplitudeLuma,
                     double amplitudeChroma)
    : m_width(width),
      m_height(height),
      m_log2W(log2W),
      m_log2H(log2H),
      m_chromaW((width + (1 << log2W) - 1) >> log2W),
      m_chromaH((height + (1 << log2H) - 1) >> log2H),
      m_limited(limited) {
    for (int p = 0; p < 3; ++p) {
        const int w = p ? m_chromaW : width, h = p ? m_chromaH : height;
        const double amp = (p ? amplitudeChroma : amplitudeLuma) / 65536.0;
        m_noise[p].resize(size_t(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) m_noise[p][size_t(y) * w + x] = float(0.5 + amp * yuvDitherOffset(x, y, p));
    }
}

namespace {

/// The chroma of row cy for blocks of BW x BH pixels, from block cx0 on (the frame's size is a
/// multiple of them: the encoder pads 4:2:0 and 4:2:2 frames to even sizes).
template <int BW, int BH>
void chromaRow(const uint16_t* rgb, int width, int chromaW, int cy, int cx0, float cs, float lo, float hi,
               const float* nbr, const float* nrr, uint8_t* b8, uint8_t* r8) {
    constexpr float inv = 1.0f / float(BW * BH);
    for (int cx = cx0; cx < chromaW; ++cx) {
        float r = 0, g = 0, b = 0;
        bool grey = true;
        for (int dy = 0; dy < BH; ++dy) {
            const uint16_t* p = rgb + (size_t(cy * BH + dy) * width + size_t(cx) * BW) * 3;
            for (int dx = 0; dx < BW; ++dx, p += 3) {
                r += float(p[0]);
                g += float(p[1]);
                b += float(p[2]);
                grey &= p[0] == p[1] && p[1] == p[2];
            }
        }
        const float luma = KR * r + KG * g + KB * b;
        // The noise includes the rounding half, and every value is positive: int() floors.
        const float vb = grey ? 128.5f : 128.0f + cs * inv * (b - luma) * CB + nbr[cx];
        const float vr = grey ? 128.5f : 128.0f + cs * inv * (r - luma) * CR + nrr[cx];
        b8[cx] = uint8_t(std::clamp(float(int(vb)), lo, hi));
        r8[cx] = uint8_t(std::clamp(float(int(vr)), lo, hi));
    }
}

}  // namespace

void YuvDither::convert(const uint16_t* rgb, uint8_t* const planes[3], const int strides[3]) const {
    // BT.709 on the sRGB values (the matrix video applies to gamma-encoded RGB).
    const float ys = (m_limited ? 219.0f : 255.0f) / 65535.0f, cs = (m_limited ? 224.0f : 255.0f) / 65535.0f;
    const float lo = m_limited ? 16.0f : 0.0f, yMax = m_limited ? 235.0f : 255.0f, cMax = m_limited ? 240.0f : 255.0f;
    for (int y = 0; y < m_height; ++y) {
        const uint16_t* s = rgb + size_t(y) * m_width * 3;
        const float* n = &m_noise[0][size_t(y) * m_width];
        uint8_t* o = planes[0] + size_t(y) * strides[0];
        // Whole packets in SIMD (the same bytes), the rest of the row one pixel at a time.
        for (int x = HWY_DYNAMIC_DISPATCH(LumaRow)(s, n, m_width, ys, lo, yMax, o); x < m_width; ++x) {
            const uint32_t r = s[3 * x], g = s[3 * x + 1], b = s[3 * x + 2];
            float v = lo + ys * (KR * float(r) + KG * float(g) + KB * float(b)) + n[x];
            v = (r | g | b) == 0 ? lo : (r & g & b) == 65535 ? yMax : v;  // black and white stay exact
            o[x] = uint8_t(std::clamp(float(int(v)), lo, yMax));
        }
    }
    const auto row =
        m_log2W ? (m_log2H ? chromaRow<2, 2> : chromaRow<2, 1>) : (m_log2H ? chromaRow<1, 2> : chromaRow<1, 1>);
    for (int cy = 0; cy < m_chromaH; ++cy) {
        const float* nb = &m_noise[1][size_t(cy) * m_chromaW];
        const float* nr = &m_noise[2][size_t(cy) * m_chromaW];
        uint8_t* b8 = planes[1] + size_t(cy) * strides[1];
        uint8_t* r8 = planes[2] + size_t(cy) * strides[2];
        int cx = 0;
        if (m_log2W && m_log2H) {
            const uint16_t* a = rgb + size_t(2 * cy) * m_width * 3;
            cx = HWY_DYNAMIC_DISPATCH(ChromaRow22)(a, a + size_t(m_width) * 3, nb, nr, m_chromaW, cs * (1.0f / 4.0f),
                                                   lo, cMax, b8, r8);
        }
        row(rgb, m_width, m_chromaW, cy, cx, cs, lo, cMax, nb, nr, b8, r8);
    }
}

}  // namespace j4d::detail
#endif
