#pragma once
// Rounding to the nearest integer, halves away from zero, without the libm call.

#include <cmath>

namespace j4d {

/// std::lround(v) for every double: inline where |v| < 2^52 (a truncation, and the fraction
/// left, exact there, against one half), the libm call beyond (huge, infinite or NaN values).
/// Files built without -fno-math-errno call libm for std::lround.
inline long roundToLong(double v) {
    if (!(std::abs(v) < 0x1p52)) return std::lround(v);
    const long t = long(v);          // toward zero, exact
    const double f = v - double(t);  // v's fraction, exact: |f| < 1 and v, t share their sign
    return t + long(f >= 0.5) - long(f <= -0.5);
}

}  // namespace j4d
