#pragma once
// Long calls from Python (render, animate): the work runs on a thread of its own while the
// calling thread waits without the GIL, waking every 50 ms to take it, run Python's signal
// handlers (Ctrl-C raises KeyboardInterrupt there) and report progress.

#include <atomic>
#include <functional>

namespace j4d::python {

/// Runs `work` on a new thread; called with the GIL held, it releases it while waiting. `poll`
/// is called with the GIL every 50 ms and once after the work has returned, and may call Python.
/// A Python exception from a signal handler (KeyboardInterrupt) or from poll sets `cancel` and is
/// raised once the work has returned: the work stops where it checks `cancel` (an animation
/// after the frame in hand), it is never abandoned. Poll goes on after a signal's exception
/// (the frames still finishing are reported; KeyboardInterrupt counts as a signal wherever it
/// lands), not after one of its own. An exception from the work is rethrown
/// (j4d::Interrupted gives way to the Python exception that caused it).
void runInterruptible(const std::function<void()>& work, std::atomic<bool>& cancel, const std::function<void()>& poll);

}  // namespace j4d::python
