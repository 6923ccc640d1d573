#include "core/interrupt.h"

#include <chrono>
#include <semaphore.h>
#include <thread>
#include <unistd.h>

namespace j4d {

std::atomic<bool> g_interruptRequested{false};
std::atomic<bool> g_interruptFrame{false};

namespace {

sem_t g_wake;
std::atomic<bool> g_watchdog{false};
std::atomic<int> g_orderly{0};

}  // namespace

bool requestInterrupt() noexcept {
    if (g_interruptRequested.exchange(true)) return false;
    if (g_watchdog.load()) ::sem_post(&g_wake);
    return true;
}

void startInterruptWatchdog(void (*beforeExit)()) {
    if (g_watchdog.load()) return;  // main starts it once, before any other thread
    ::sem_init(&g_wake, 0, 0);
    std::thread([beforeExit] {
        while (::sem_wait(&g_wake) != 0) {
        }
        using namespace std::chrono;
        const auto start = steady_clock::now();
        std::this_thread::sleep_for(milliseconds(FRAME_GRACE_MS));
        g_interruptFrame = true;
        std::this_thread::sleep_until(start + milliseconds(EXIT_BOUND_MS));
        while (g_orderly.load() > 0) std::this_thread::sleep_for(milliseconds(10));
        if (beforeExit) beforeExit();
        static const char msg[] = "julia4d: interrupted\n";
        [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
        ::_exit(130);
    }).detach();
    // Only now may requestInterrupt post: the semaphore is ready. A signal that came before
    // found no watchdog, so it is posted here.
    g_watchdog = true;
    if (g_interruptRequested.load()) ::sem_post(&g_wake);
}

OrderlyStop::OrderlyStop() {
    ++g_orderly;
}
OrderlyStop::~OrderlyStop() {
    --g_orderly;
}

void holdOrderlyStopUntilExit() {
    ++g_orderly;
}

}  // namespace j4d
