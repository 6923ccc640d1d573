#pragma once
// Which of Highway's instruction sets the packet kernels run on, and forcing one (every test that
// compares the targets' results does).

#include <cstdint>
#include <string>
#include <vector>

namespace j4d {

/// Name of the instruction set marchPacket runs on here (e.g. "AVX3").
const char* simdTarget();

/// The instruction sets (Highway target bits) this machine can run, best first.
std::vector<int64_t> simdTargets();
/// Makes every Highway kernel of the process use only the given target (Highway has one chosen
/// target: the marcher, the cone chains, the shading kernels and the other src/*/*_simd.cpp
/// alike), for tests and benchmarks; 0 restores the best.
void forceSimdTarget(int64_t target);
/// Highway's name of a target bit.
std::string simdTargetName(int64_t target);

}  // namespace j4d
