#pragma once
// Temporaries: every output is written under a temporary sibling and renamed when whole, so a
// file under its final name is always complete.
//
// A temporary's name says who wrote it: "dir/.NAME.tmp-HOST-PID-RUN-RAND.EXT", where HOST is
// the host name (characters other than letters, digits and '_' become '_'), PID the writer's
// process id, RUN a hash of the machine's boot id and the process's start time (so a reused pid
// is told apart), and RAND a random number (two temporaries of one process never collide).
// On shared storage only the host that wrote a temporary can prove its writer dead:
// removeStaleTemporaries() removes those of this host whose process is gone (or whose pid now
// belongs to another process) and leaves every other host's alone.

#include <string>

namespace j4d {

/// A fresh temporary sibling of path that keeps its extension.
std::string tempSibling(const std::string& path);

/// Who wrote a temporary, read back from its name.
struct TempOwner {
    std::string host;
    long pid = 0;
    std::string run;
};
/// True (and `owner` filled) if `fileName` is a temporary's name in the format above.
bool parseTempName(const std::string& fileName, TempOwner& owner);

enum class TempState { Live, Dead, Unknown };
/// Dead: this host's, and its process is gone or is another process now. Unknown: another
/// host's. Live: this host's, and its process runs.
TempState tempState(const TempOwner& owner);

/// Removes the provably dead temporaries in `dir`; returns how many.
int removeStaleTemporaries(const std::string& dir);

/// This host's name as it appears in temporaries.
std::string tempHostName();

/// Renames `tmp` to `path` (replacing it). On failure removes tmp and throws RuntimeError with
/// the system's reason.
void commitTemporary(const std::string& tmp, const std::string& path);

/// Temporaries being written right now, so a second Ctrl-C can remove them before the process
/// exits at once. Registration is cheap; removeRegisteredTemporaries() is async-signal-safe.
class ScopedTemporary {
  public:
    explicit ScopedTemporary(const std::string& path);
    ~ScopedTemporary();
    ScopedTemporary(const ScopedTemporary&) = delete;
    ScopedTemporary& operator=(const ScopedTemporary&) = delete;

  private:
    int m_slot;
};
void removeRegisteredTemporaries() noexcept;

}  // namespace j4d
