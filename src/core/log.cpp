#include "core/log.h"

#include <atomic>
#include <string>
#include <unistd.h>

namespace j4d {

namespace {
std::atomic<bool> g_verbose{false};
}

void setVerbose(bool on) {
    g_verbose = on;
}

bool verbose() {
    return g_verbose;
}

void logLibrary(std::string_view lib, std::string_view text) {
    if (!g_verbose || text.empty()) return;
    std::string line = "julia4d: ";
    line.append(lib).append(": ").append(text);  // libav's pieces of a line carry their own \n
    for (size_t done = 0; done < line.size();) {
        ssize_t n = ::write(2, line.data() + done, line.size() - done);
        if (n <= 0) return;
        done += size_t(n);
    }
}

}  // namespace j4d
