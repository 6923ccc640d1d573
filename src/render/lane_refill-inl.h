// Lane scheduling for the packet kernels with lane refill (the marcher, the cone chains, the
// shadow rays): when a packet takes new work, and how a finished march drains.
// Like math/algebra-inl.h and render/lanes-inl.h this file has no include guard on purpose: the
// packet kernels (render/*_simd.cpp) include it inside each Highway target namespace (after
// `namespace hn = hwy::HWY_NAMESPACE;`), so it is compiled once per instruction set. It must
// not include anything itself; it needs render/lanes-inl.h before it.

/// A packet of N lanes takes new work once fewer than this many lanes are busy: two idle lanes
/// at 4 lanes or more (a refill costs some 40 vector operations whatever it takes: waiting for
/// a second idle lane measured 6% faster a paper frame), else any idle lane.
inline size_t refillThreshold(size_t N) {
    return N >= 4 ? N - 1 : N;
}

/// One round of a lane-refill loop: each packet with fewer than `below` busy lanes takes new
/// work (refill(S), which advances `next`) while items are left; returns whether any lane of any
/// packet is busy afterwards.
template <int STREAMS, class D, class Stream, class Refill>
HWY_INLINE bool refillStreams(D df, Stream (&st)[STREAMS], const size_t& next, size_t count, size_t below,
                              const Refill& refill) {
    bool busy = false;
    for (Stream& S : st) {
        if (next < count && hn::CountTrue(df, S.active) < below) refill(S);
        busy |= !hn::AllFalse(df, S.active);
    }
    return busy;
}

/// Once a march has nothing left to take, it drains: its busy lanes are moved into as few
/// packets as hold them, and only those packets run (an orbit loop costs the same for one busy
/// lane or sixteen). The cone chains use it: their lengths vary widely, and draining, two thirds
/// of their lane-iterations idled (the defaults at 1280x720, AVX-512). The rays' marcher does
/// not: its batches are longer and its drains shorter, and on AVX2 moving lanes cost more
/// instructions than it saved (callgrind, the defaults at 640x360). A lane's state (`fields` of its
/// packet, its relax bit and the item it holds, `ray`) moves whole, so an item's arithmetic is
/// the same in whichever lane it ends. The finished lanes are written out first (`refill`,
/// which takes nothing now). Returns how many packets, from the first, hold busy lanes; the
/// others are left empty.
template <int STREAMS, class D, class Stream, class Refill, class Fields>
HWY_INLINE int drainLanes(D df, Stream* st, const Refill& refill, const Fields& fields) {
    const size_t N = hn::Lanes(df);
    uint64_t bits[STREAMS];
    size_t total = 0;
    int last = 0;
    for (int h = 0; h < STREAMS; ++h) {
        bits[h] = maskBits(df, st[h].active);
        total += size_t(__builtin_popcountll(bits[h]));
        if (bits[h]) last = h + 1;
    }
    const int need = int((total + N - 1) / N);
    if (need >= last) return last;
    for (int h = 0; h < STREAMS; ++h) refill(st[h]);
    constexpr size_t FIELDS = std::tuple_size<decltype(fields(st[0]))>::value;
    alignas(64) float v[STREAMS][FIELDS][64];
    uint64_t relax[STREAMS];
    for (int h = 0; h < last; ++h) {
        const auto f = fields(st[h]);
        for (size_t m = 0; m < FIELDS; ++m) hn::Store(*f[m], df, v[h][m]);
        relax[h] = maskBits(df, st[h].relax);
    }
    const uint64_t all = N >= 64 ? ~0ull : (1ull << N) - 1;
    int g = 0;
    for (int h = need; h < last; ++h)
        for (uint64_t b = bits[h]; b; b &= b - 1) {
            const int i = __builtin_ctzll(b);
            while (!(~bits[g] & all)) ++g;  // the first packet with a free lane (there is one)
            const int j = __builtin_ctzll(~bits[g] & all);
            for (size_t m = 0; m < FIELDS; ++m) v[g][m][j] = v[h][m][i];
            relax[g] = (relax[g] & ~(1ull << j)) | (((relax[h] >> i) & 1) << j);
            st[g].ray[j] = st[h].ray[i], st[h].ray[i] = -1;
            bits[g] |= 1ull << j;
        }
    for (int h = 0; h < last; ++h) {
        const auto f = fields(st[h]);
        for (size_t m = 0; m < FIELDS; ++m) *f[m] = hn::Load(df, v[h][m]);
        st[h].active = bitsMask(df, h < need ? bits[h] : 0);
        st[h].relax = bitsMask(df, relax[h]);
    }
    return need;
}
