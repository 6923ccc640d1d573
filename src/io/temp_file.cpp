#include "io/temp_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <random>
#include <signal.h>
#include <unistd.h>

#include "core/error.h"

namespace j4d {

namespace fs = std::filesystem;

namespace {

std::string readSmallFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string s;
    char buf[1024];
    in.read(buf, sizeof buf);
    s.assign(buf, size_t(in.gcount()));
    return s;
}

/// Field 22 of /proc/PID/stat: the start time in clock ticks since boot; "" if unreadable.
std::string startTime(long pid) {
    std::string stat = readSmallFile("/proc/" + std::to_string(pid) + "/stat");
    size_t close = stat.rfind(')');  // the command name may hold spaces and parentheses
    if (close == std::string::npos) return "";
    size_t pos = close + 2;  // field 3 starts here
    for (int field = 3; field < 22 && pos != std::string::npos; ++field) {
        pos = stat.find(' ', pos);
        if (pos != std::string::npos) ++pos;
    }
    if (pos == std::string::npos) return "";
    return stat.substr(pos, stat.find(' ', pos) - pos);
}

std::string bootId() {
    static const std::string id = readSmallFile("/proc/sys/kernel/random/boot_id");
    return id;
}

/// A short hash of (boot id, start time): equal for the same process, different for a reused pid.
std::string runToken(long pid) {
    std::string st = startTime(pid);
    if (st.empty()) return "";
    uint64_t h = 1469598103934665603ull;
    for (char c : bootId() + ":" + st) h = (h ^ uint8_t(c)) * 1099511628211ull;
    return fmt::format("{:08x}", uint32_t(h ^ (h >> 32)));
}

bool isHex(const std::string& s) {
    return !s.empty() && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

constexpr int SLOTS = 64;
constexpr size_t SLOT_BYTES = 4096;
std::atomic<int> g_slotState[SLOTS];  // 0 free, 1 being filled, 2 holds a path
char g_slotPath[SLOTS][SLOT_BYTES];

}  // namespace

std::string tempHostName() {
    static const std::string host = [] {
        char buf[256] = {0};
        if (::gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) std::strcpy(buf, "unknown");
        std::string h = buf;
        for (char& c : h)
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
        return h;
    }();
    return host;
}

std::string tempSibling(const std::string& path) {
    static const std::string self = [] {
        long pid = long(::getpid());
        std::string run = runToken(pid);
        return fmt::format("{}-{}-{}", tempHostName(), pid, run.empty() ? "0" : run);
    }();
    thread_local std::mt19937_64 rng{std::random_device{}()};
    fs::path p(path);
    std::string name =
        fmt::format(".{}.tmp-{}-{:06x}{}", p.stem().string(), self, rng() & 0xffffff, p.extension().string());
    return (p.parent_path() / name).string();
}

bool parseTempName(const std::string& fileName, TempOwner& owner) {
    if (fileName.size() < 2 || fileName[0] != '.') return false;
    size_t tag = fileName.rfind(".tmp-");
    if (tag == std::string::npos || tag == 0) return false;
    std::string rest = fileName.substr(tag + 5);
    // HOST-PID-RUN-RAND[.EXT]; HOST holds no '-'.
    size_t dot = rest.find('.');
    std::string id = rest.substr(0, dot);
    std::vector<std::string> parts;
    size_t start = 0;
    for (size_t i = 0; i <= id.size(); ++i)
        if (i == id.size() || id[i] == '-') {
            parts.push_back(id.substr(start, i - start));
            start = i + 1;
        }
    if (parts.size() != 4 || parts[0].empty()) return false;
    if (parts[1].empty() || parts[1].size() > 9 || parts[1].find_first_not_of("0123456789") != std::string::npos)
        return false;
    if (!isHex(parts[2]) || !isHex(parts[3])) return false;
    owner.host = parts[0];
    owner.pid = std::stol(parts[1]);
    owner.run = parts[2];
    return true;
}

TempState tempState(const TempOwner& o) {
    if (o.host != tempHostName()) return TempState::Unknown;
    if (o.pid <= 0) return TempState::Unknown;
    if (::kill(pid_t(o.pid), 0) != 0 && errno == ESRCH) return TempState::Dead;
    std::string now = runToken(o.pid);
    // The pid runs: the same process if its run token matches. An unreadable /proc says nothing.
    if (now.empty() || o.run == "0") return TempState::Live;
    return now == o.run ? TempState::Live : TempState::Dead;
}

int removeStaleTemporaries(const std::string& dirName) {
    fs::path dir = dirName.empty() ? fs::path(".") : fs::path(dirName);
    int removed = 0;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return 0;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
        TempOwner o;
        if (!parseTempName(it->path().filename().string(), o)) continue;
        std::error_code rc;
        if (tempState(o) == TempState::Dead && it->is_regular_file(rc) && fs::remove(it->path(), rc)) ++removed;
    }
    return removed;
}

void commitTemporary(const std::string& tmp, const std::string& path) {
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        int err = errno;
        ::unlink(tmp.c_str());
        throw RuntimeError("cannot rename the finished file to " + path + ": " + std::strerror(err));
    }
}

ScopedTemporary::ScopedTemporary(const std::string& path) : m_slot(-1) {
    if (path.size() >= SLOT_BYTES) return;
    for (int i = 0; i < SLOTS; ++i) {
        int expected = 0;
        if (g_slotState[i].compare_exchange_strong(expected, 1)) {
            std::memcpy(g_slotPath[i], path.c_str(), path.size() + 1);
            g_slotState[i].store(2, std::memory_order_release);
            m_slot = i;
            return;
        }
    }
}

ScopedTemporary::~ScopedTemporary() {
    if (m_slot >= 0) g_slotState[m_slot].store(0, std::memory_order_release);
}

void removeRegisteredTemporaries() noexcept {
    for (int i = 0; i < SLOTS; ++i)
        if (g_slotState[i].load(std::memory_order_acquire) == 2) ::unlink(g_slotPath[i]);
}

}  // namespace j4d
