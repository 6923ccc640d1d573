#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <oneapi/tbb/global_control.h>

// TBB's worker threads are joined before the process exits, so none of them is still exiting
// while LeakSanitizer's exit-time check runs (its tracer can crash on such a thread: seen as
// "Tracer caught signal 11" after a test case had passed).
int main(int argc, char** argv) {
    tbb::task_scheduler_handle workers{tbb::attach{}};
    const int status = Catch::Session().run(argc, argv);
    tbb::finalize(workers, std::nothrow);
    return status;
}
