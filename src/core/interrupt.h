#pragma once
// One interrupt model for every command. The first SIGINT/SIGTERM sets a flag
// (requestInterrupt, async-signal-safe); every long loop (loading, validation, sampling, scanning
// a sequence, decoding audio, resume checks, encoding, jobs) calls checkInterrupt(), which throws
// Interrupted (main: exit 130). A watchdog thread (startInterruptWatchdog) bounds the time from
// the signal to the exit where a loop sits inside a library call (a YAML parse, a decoder): it
// ends the frame in hand after FRAME_GRACE_MS, and the process after EXIT_BOUND_MS unless an
// OrderlyStop is finishing what is already whole (a video's last packets).

#include <atomic>

#include "core/error.h"

namespace j4d {

/// Set by the first SIGINT/SIGTERM (or requestInterrupt); render options' `cancel` may point here.
extern std::atomic<bool> g_interruptRequested;
/// Set by the watchdog FRAME_GRACE_MS after the interrupt: the frame being rendered stops too.
extern std::atomic<bool> g_interruptFrame;

inline constexpr int FRAME_GRACE_MS = 500;
inline constexpr int EXIT_BOUND_MS = 900;

inline bool interruptRequested() {
    return g_interruptRequested.load(std::memory_order_relaxed);
}
/// The cheap check the long loops call: throws Interrupted once an interrupt was requested.
inline void checkInterrupt() {
    if (interruptRequested()) throw Interrupted();
}

/// Sets the flag and wakes the watchdog; false when it was already set (a second interrupt).
/// Async-signal-safe.
bool requestInterrupt() noexcept;

/// Starts the watchdog (once, in main). `beforeExit` (async-signal-safe: it removes the
/// temporaries being written) runs before it ends the process with status 130.
void startInterruptWatchdog(void (*beforeExit)());

/// While one is alive the watchdog does not end the process: the interrupted run is writing out
/// what is already whole (a video's encoder flush and trailer), or stops by itself (the studio).
/// A second Ctrl-C still aborts at once.
class OrderlyStop {
  public:
    OrderlyStop();
    ~OrderlyStop();
    OrderlyStop(const OrderlyStop&) = delete;
    OrderlyStop& operator=(const OrderlyStop&) = delete;
};

/// Holds the watchdog off until the process exits, for a run that stops by itself and returns
/// its own status (the studio): no moment between its return and the exit is left to the race.
void holdOrderlyStopUntilExit();

}  // namespace j4d
