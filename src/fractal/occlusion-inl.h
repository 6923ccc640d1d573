// The ambient occlusion's weighting of its taps, in one place for the light fit (fractal/
// light_fit.cpp, in double) and the renderer's occlusion kernel (render/light_simd.cpp,
// float lanes). Like math/algebra-inl.h this file has no include guard on purpose: light_fit.cpp
// includes it in namespace j4d and render/light_simd.cpp once more inside each Highway target
// namespace. It must not include anything itself.

/// Tap j (1..taps) of the occlusion lies at height radius j / taps along the normal.
template <class S>
inline S aoTapHeight(S radius, int j, int taps) {
    return radius * S(j) / S(taps);
}

/// The occlusion factor from the taps' distances to the set, dist(j) for tap j: each tap counts
/// the share of its height h_j the set takes away, clamp((h_j - d_j) / h_j, 0, 1), weighted
/// 1 / j, and `strength` scales the sum's share of the most it can be, S = sum_j 1 / j:
/// 1 - strength min(1, s / S). T is the scalar S or a vector of S lanes; op.set(x) makes a T of
/// an S, op.min and op.max are T's minimum and maximum.
template <class S, class T, class Ops, class Dist>
inline T aoFactor(const Ops& op, int taps, S radius, S strength, Dist&& dist) {
    S most = 0;  // the sum's largest value: every tap fully taken
    for (int j = 1; j <= taps; ++j) most += S(1) / S(j);
    const T zero = op.set(S(0)), one = op.set(S(1));
    T sum = zero;
    for (int j = 1; j <= taps; ++j) {
        const T h = op.set(aoTapHeight(radius, j, taps)), d = dist(j);
        sum = sum + op.min(one, op.max(zero, (h - d) / h)) / op.set(S(j));
    }
    return one - op.set(strength) * op.min(one, sum / op.set(most));
}
