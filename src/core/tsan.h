#pragma once
// Telling ThreadSanitizer about the hand-overs it cannot see: oneTBB's libtbb.so is not
// instrumented, so neither the fork of a parallel loop (the caller's writes before it) nor its
// join (the workers' writes before the caller goes on) orders anything for TSan. A release on
// one address paired with an acquire on it adds that order; elsewhere these compile to nothing.

#if defined(__SANITIZE_THREAD__)
#define J4D_TSAN_FORK_JOIN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define J4D_TSAN_FORK_JOIN 1
#endif
#endif
#ifdef J4D_TSAN_FORK_JOIN
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace j4d::detail {

inline void tsanRelease([[maybe_unused]] const void* addr) {
#ifdef J4D_TSAN_FORK_JOIN
    __tsan_release(const_cast<void*>(addr));
#endif
}

inline void tsanAcquire([[maybe_unused]] const void* addr) {
#ifdef J4D_TSAN_FORK_JOIN
    __tsan_acquire(const_cast<void*>(addr));
#endif
}

}  // namespace j4d::detail
