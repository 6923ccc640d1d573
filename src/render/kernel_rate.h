#pragma once
// The bare kernel's rate, the yardstick julia4d bench measures the renderer against.


namespace j4d {

/// The machine's own rate for the bare kernel on one thread: q = q^2 + mu (quaternions, float,
/// no bailout test, no masks) over independent SIMD packets, in applications of f per second.
/// The benchmark compares the renderer's rate against it.
double kernelRate(double seconds);

}  // namespace j4d
