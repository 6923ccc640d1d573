// Debian's Highway 1.0.3 calibrates its nanobenchmark timer when libhwy.so is loaded: a static
// initialiser in nanobenchmark.cc calls hwy::platform::TimerResolution(), which times 65536
// back-to-back serialising timer reads. That took 3 ms of the 10.5 ms a `julia4d --version`
// took on the project's machines (docs/performance.md, "Start-up"), in every process: every
// render of a farm, every shard. The initialiser calls it through libhwy's PLT, so the dynamic
// linker binds it to this definition in the executable (exported: ENABLE_EXPORTS) first.
//
// The value only feeds hwy::Measure (Highway's nanobenchmark), which julia4d does not use;
// julia4d's own timings (kernel rate, bench) use steady_clock. Remove this file before calling
// hwy::Measure, or after moving to a Highway that calibrates on first use.

#include <hwy/nanobenchmark.h>

namespace hwy::platform {

uint64_t TimerResolution() {
    return 0;  // unknown: not measured
}

}  // namespace hwy::platform
