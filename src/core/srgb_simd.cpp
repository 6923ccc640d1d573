// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/srgb_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "core/srgb_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

int DitherRow(const float* rgba, int width, int y, const float* scaled, int bins, unsigned char* out) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::RebindToUnsigned<decltype(df)> du;
    const hn::Rebind<uint8_t, decltype(df)> d8;
    const int N = int(hn::Lanes(df));
    const int done = width / N * N;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), top = hn::Set(df, 255.0f);
    const auto binsF = hn::Set(df, float(bins));
    const auto lastBin = hn::Set(di, bins);
    const auto lane = hn::Iota(du, 0);
    const uint32_t rowHash = uint32_t(y) * 0xd8163841u;
    for (int x = 0; x < done; x += N) {
        hn::Vec<decltype(df)> ch[4];
        hn::LoadInterleaved4(df, rgba + size_t(x) * 4, ch[0], ch[1], ch[2], ch[3]);
        hn::Vec<decltype(d8)> bytes[3];
        const auto xs = hn::Add(hn::Set(du, uint32_t(x)), lane);
        for (int c = 0; c < 3; ++c) {
            // ditherOffset(x, y, c)
            auto h = hn::Xor(hn::Xor(hn::Mul(xs, hn::Set(du, 0x8da6b343u)), hn::Set(du, rowHash)),
                             hn::Set(du, uint32_t(c) * 0xcb1ab31fu));
            h = hn::Xor(h, hn::ShiftRight<16>(h));
            h = hn::Mul(h, hn::Set(du, 0x7feb352du));
            h = hn::Xor(h, hn::ShiftRight<15>(h));
            h = hn::Mul(h, hn::Set(du, 0x846ca68bu));
            h = hn::Xor(h, hn::ShiftRight<16>(h));
            const auto lo16 = hn::BitCast(di, hn::And(h, hn::Set(du, 0xffffu)));
            const auto hi16 = hn::BitCast(di, hn::ShiftRight<16>(h));
            const auto noise = hn::Mul(hn::ConvertTo(df, hn::Sub(lo16, hi16)), hn::Set(df, 1.0f / 65536.0f));
            // SrgbTable::encoded(v), then dithered()
            const auto v = ch[c];
            const auto inside = hn::And(v > zero, v < one);  // else 0 (also NaN) or 255
            const auto f = hn::Mul(v, binsF);
            const auto bin = hn::Min(hn::Max(hn::ConvertTo(di, hn::IfThenElse(inside, f, zero)), hn::Zero(di)), lastBin);
            const auto s0 = hn::GatherIndex(df, scaled, bin);
            const auto s1 = hn::GatherIndex(df, scaled + 1, bin);
            const auto enc = hn::Add(s0, hn::Mul(hn::Sub(f, hn::ConvertTo(df, bin)), hn::Sub(s1, s0)));
            auto e = hn::Floor(hn::Add(hn::Add(enc, noise), half));
            e = hn::Min(hn::Max(e, zero), top);
            e = hn::IfThenElse(inside, e, hn::IfThenElseZero(v >= one, top));
            bytes[c] = hn::DemoteTo(d8, hn::ConvertTo(di, e));
        }
        hn::StoreInterleaved3(bytes[0], bytes[1], bytes[2], d8, out + size_t(x) * 3);
    }
    return done;
}

int Srgb16Row(const float* rgba, int width, const float* pairs, int bins, uint16_t* out) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::Rebind<uint16_t, decltype(df)> d16;
    const int N = int(hn::Lanes(df));
    const int done = width / N * N;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), w16 = hn::Set(df, 257.0f);
    const auto binsF = hn::Set(df, float(bins));
    const auto lastBin = hn::Set(di, bins);
    const auto top = hn::Set(di, 65535);
    for (int x = 0; x < done; x += N) {
        hn::Vec<decltype(df)> ch[4];
        hn::LoadInterleaved4(df, rgba + size_t(x) * 4, ch[0], ch[1], ch[2], ch[3]);
        hn::Vec<decltype(d16)> words[3];
        for (int c = 0; c < 3; ++c) {
            // SrgbTable::encoded(v) x 257 + 0.5, truncated, as toSrgb16's scalar code
            const auto v = ch[c];
            const auto inside = hn::And(v > zero, v < one);  // else 0 (also NaN) or 65535
            const auto f = hn::Mul(v, binsF);
            const auto bin =
                hn::Min(hn::Max(hn::ConvertTo(di, hn::IfThenElse(inside, f, zero)), hn::Zero(di)), lastBin);
#if HWY_TARGET == HWY_SCALAR
            const auto s0 = hn::GatherIndex(df, pairs, hn::Add(bin, bin));
            const auto s1 = hn::GatherIndex(df, pairs + 1, hn::Add(bin, bin));
#else
            // A bin's two edges in one 64-bit gather: half the elements of two 32-bit gathers,
            // which cost by the element (the gathers were most of this loop).
            const hn::Repartition<uint64_t, decltype(df)> d64;
            const hn::RebindToSigned<decltype(d64)> di64;
            const hn::Half<decltype(di)> dh;
            const uint64_t* table = reinterpret_cast<const uint64_t*>(pairs);
            const auto lo = hn::BitCast(df, hn::GatherIndex(d64, table, hn::PromoteTo(di64, hn::LowerHalf(dh, bin))));
            const auto hi = hn::BitCast(df, hn::GatherIndex(d64, table, hn::PromoteTo(di64, hn::UpperHalf(dh, bin))));
            const auto s0 = hn::ConcatEven(df, hi, lo), s1 = hn::ConcatOdd(df, hi, lo);
#endif
            const auto enc = hn::Add(s0, hn::Mul(hn::Sub(f, hn::ConvertTo(df, bin)), hn::Sub(s1, s0)));
            const auto e = hn::ConvertTo(di, hn::Add(hn::Mul(enc, w16), half));
            const auto word =
                hn::IfThenElse(hn::RebindMask(di, inside), e, hn::IfThenElseZero(hn::RebindMask(di, v >= one), top));
            words[c] = hn::DemoteTo(d16, word);
        }
        hn::StoreInterleaved3(words[0], words[1], words[2], d16, out + size_t(x) * 3);
    }
    return done;
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d::detail {

HWY_EXPORT(DitherRow);
HWY_EXPORT(Srgb16Row);

int ditherRow(const float* rgba, int width, int y, const float* scaled, int bins, unsigned char* out) {
    return HWY_DYNAMIC_DISPATCH(DitherRow)(rgba, width, y, scaled, bins, out);
}

int srgb16Row(const float* rgba, int width, const float* pairs, int bins, uint16_t* out) {
    return HWY_DYNAMIC_DISPATCH(Srgb16Row)(rgba, width, pairs, bins, out);
}

}  // namespace j4d::detail
#endif
