// Moving partial packets between arrays and SIMD vectors, shared by the packet kernels. Like
// math/algebra-inl.h this file has no include guard on purpose: the packet kernels
// (render/*_simd.cpp) include it inside each Highway target namespace (after
// `namespace hn = hwy::HWY_NAMESPACE;`), so it is compiled once per instruction set. It must
// not include anything itself.

/// Loads lanes [base, base + lanes) of src; lanes past the end read 0.
template <class D>
HWY_INLINE hn::Vec<D> loadLanes(D df, const hn::TFromD<D>* src, size_t base, size_t lanes) {
    if (lanes == hn::Lanes(df)) return hn::LoadU(df, src + base);
    alignas(64) hn::TFromD<D> buf[64] = {};
    for (size_t i = 0; i < lanes; ++i) buf[i] = src[base + i];
    return hn::Load(df, buf);
}

/// Stores the first `lanes` lanes of v to dst + base.
template <class D>
HWY_INLINE void storeLanes(D df, hn::Vec<D> v, hn::TFromD<D>* dst, size_t base, size_t lanes) {
    alignas(64) hn::TFromD<D> buf[64];
    hn::Store(v, df, buf);
    for (size_t i = 0; i < lanes; ++i) dst[base + i] = buf[i];
}

/// Adds the first `lanes` lanes of an iteration counter to dst + base.
template <class DI>
HWY_INLINE void addLanes(DI di, hn::Vec<DI> v, uint32_t* dst, size_t base, size_t lanes) {
    alignas(64) hn::TFromD<DI> buf[64];
    hn::Store(v, di, buf);
    for (size_t i = 0; i < lanes; ++i) dst[base + i] += uint32_t(buf[i]);
}

/// Whether D's masks are AVX-512's 16-bit mask registers (a full 512-bit vector of 32-bit lanes):
/// maskBits and bitsMask then move the register's bits directly. Through StoreMaskBits and
/// LoadMaskBits they went through bytes in memory, and a load of bytes just stored separately
/// cannot be forwarded from the store buffer: it waits for the stores to reach the cache.
template <class D>
constexpr bool maskIsK16() {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    return sizeof(hn::TFromD<D>) == 4 && hn::MaxLanes(D()) == 16;
#else
    return false;
#endif
}

/// The lanes of `mask` as bits (lane i = bit i); at most 64 lanes.
template <class D>
HWY_INLINE uint64_t maskBits(D d, hn::Mask<D> mask) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    if constexpr (maskIsK16<D>()) return uint64_t(static_cast<uint16_t>(mask.raw));
#endif
    uint8_t bytes[8] = {};
    hn::StoreMaskBits(d, mask, bytes);
    uint64_t bits = 0;
    for (int i = 7; i >= 0; --i) bits = (bits << 8) | bytes[i];
    return bits;
}

/// The mask whose lane i is bit i of `bits`.
template <class D>
HWY_INLINE hn::Mask<D> bitsMask(D d, uint64_t bits) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    if constexpr (maskIsK16<D>()) {
        hn::Mask<D> m;
        m.raw = static_cast<__mmask16>(bits);
        return m;
    }
#endif
    uint8_t bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = uint8_t(bits >> (8 * i));
    return hn::LoadMaskBits(d, bytes);
}

/// The lanes of a packet not in `active`, as bits.
template <class D>
HWY_INLINE uint64_t idleLanes(D d, hn::Mask<D> active) {
    const size_t n = hn::Lanes(d);
    return maskBits(d, hn::Not(active)) & (n >= 64 ? ~0ull : (1ull << n) - 1);
}

/// `old` with the lanes of `take` (bits) replaced by src[0], src[1], ... in lane order, the lowest
/// lane src[0]: the inputs of the items refillLanes just gave out. AVX-512 loads them with one
/// masked expand; elsewhere they are placed through a buffer (whose load, right after single
/// stores, waits for them to reach the cache: the stall the expand avoids).
template <class D>
HWY_INLINE hn::Vec<D> expandLanes(D d, uint64_t take, const hn::TFromD<D>* src, hn::Vec<D> old) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    if constexpr (maskIsK16<D>() && hwy::IsSame<hn::TFromD<D>, float>())
        return hn::Vec<D>{_mm512_mask_expandloadu_ps(old.raw, static_cast<__mmask16>(take), src)};
#endif
    alignas(64) hn::TFromD<D> buf[64];
    hn::Store(old, d, buf);
    size_t n = 0;
    for (uint64_t b = take; b; b &= b - 1) buf[__builtin_ctzll(b)] = src[n++];
    return hn::Load(d, buf);
}

/// `old` with the lanes of `take` (bits) replaced by first, first + 1, ... in lane order: the
/// items takeLanes just gave out. On AVX-512 the lanes 0 .. 15 are a constant plus first in a
/// register: hn::Iota stores its lanes one by one and loads them as a vector, a load that
/// cannot be forwarded from the stores (docs/performance.md: the lane refill's ray numbers).
template <class DI>
HWY_INLINE hn::Vec<DI> expandIota(DI di, uint64_t take, int32_t first, hn::Vec<DI> old) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    if constexpr (maskIsK16<DI>()) {
        const __m512i items = _mm512_add_epi32(_mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0),
                                               _mm512_set1_epi32(first));
        return hn::Vec<DI>{_mm512_mask_expand_epi32(old.raw, static_cast<__mmask16>(take), items)};
    }
#endif
    alignas(64) int32_t buf[64];
    hn::Store(old, di, buf);
    for (uint64_t b = take; b; b &= b - 1) buf[__builtin_ctzll(b)] = first++;
    return hn::Load(di, buf);
}

/// The idle lanes (bits) that take the stream's next items, in lane order: all of them while
/// items remain, else the lowest count - next. Advances next past the items taken.
HWY_INLINE uint64_t takeLanes(uint64_t idle, size_t& next, size_t count) {
    const size_t left = count - next;
    while (size_t(__builtin_popcountll(idle)) > left) idle &= ~(1ull << (63 - __builtin_clzll(idle)));
    next += size_t(__builtin_popcountll(idle));
    return idle;
}

/// Gives the idle lanes of a packet the next items of a stream (the kernels that refill lanes as
/// their rays finish): for each lane in `idle`, done(lane, item) if it held an item (it then holds
/// none), then the lane takes the next item while items remain. held[lane] is the item a lane
/// holds, -1 for none; next is the stream's next item. Returns the lanes that took an item, as
/// bits: they took consecutive items in lane order, the lowest lane item `next` had on entry, so
/// expandLanes loads their inputs from there.
template <class Done>
HWY_INLINE uint64_t refillLanes(uint64_t idle, int* held, size_t& next, size_t count, const Done& done) {
    uint64_t took = 0;
    for (uint64_t b = idle; b; b &= b - 1) {
        const int i = __builtin_ctzll(b);
        if (held[i] >= 0) done(i, size_t(held[i])), held[i] = -1;
        if (next < count) {
            held[i] = int(next++);
            took |= 1ull << i;
        }
    }
    return took;
}
