#include "python/interruptible.h"

#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "core/error.h"

namespace py = pybind11;

namespace j4d::python {

void runInterruptible(const std::function<void()>& work, std::atomic<bool>& cancel, const std::function<void()>& poll) {
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::exception_ptr failure;
    std::optional<py::error_already_set> pending;  // the first Python exception while waiting
    std::exception_ptr pollFailure;                // or a C++ one from poll (a failed cast)
    bool pollFailed = false;                       // poll raised: it is not called again
    auto record = [&](py::error_already_set& e) {
        cancel = true;
        if (!pending && !pollFailure) pending.emplace(std::move(e));
    };
    auto check = [&](bool signals) {
        try {
            if (signals && PyErr_CheckSignals() != 0) throw py::error_already_set();
        } catch (py::error_already_set& e) {
            record(e);
        }
        if (pollFailed) return;
        // After Ctrl-C, poll still reports the frames that finish (the one in hand).
        try {
            poll();
        } catch (py::error_already_set& e) {
            // Ctrl-C that lands in poll's Python code is a signal like the others.
            if (!e.matches(PyExc_KeyboardInterrupt)) pollFailed = true;
            record(e);
        } catch (...) {
            pollFailed = true;
            cancel = true;
            if (!pending && !pollFailure) pollFailure = std::current_exception();
        }
    };
    std::thread worker([&] {
        try {
            work();
        } catch (...) {
            failure = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(m);
        done = true;
        cv.notify_all();
    });
    {
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> lock(m);
        while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
            lock.unlock();
            {
                py::gil_scoped_acquire gil;
                check(true);
            }
            lock.lock();
        }
    }
    worker.join();
    check(false);  // the last frames' progress
    if (failure) {
        try {
            std::rethrow_exception(failure);
        } catch (const Interrupted&) {
            if (!pending && !pollFailure) throw;
        }
    }
    if (pending) throw *pending;
    if (pollFailure) std::rethrow_exception(pollFailure);
}

}  // namespace j4d::python
