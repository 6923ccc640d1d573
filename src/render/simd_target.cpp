// The instruction sets the packet kernels run on (render/simd_target.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/simd_target.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <cstdint>
#include <string>
#include <vector>

#include "render/simd_target.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;


const char* TargetName() {
    return hwy::TargetName(HWY_TARGET);
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(TargetName);

const char* simdTarget() {
    return HWY_DYNAMIC_DISPATCH(TargetName)();
}

std::vector<int64_t> simdTargets() {
    std::vector<int64_t> out;
    int64_t supported = hwy::SupportedTargets() & HWY_TARGETS;
    for (int64_t bit = 1; bit != 0 && bit <= supported; bit <<= 1)
        if (supported & bit) out.push_back(bit);  // lower bits are better targets
    return out;
}

void forceSimdTarget(int64_t target) {
    hwy::SetSupportedTargetsForTest(target);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
}

std::string simdTargetName(int64_t target) {
    return hwy::TargetName(target);
}

}  // namespace j4d
#endif
