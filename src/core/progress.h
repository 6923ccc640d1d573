#pragma once
// Progress on stderr: a redrawn bar with frames per second and ETA on a terminal, one plain line
// per frame otherwise, nothing when quiet. Thread-safe: frames may be reported from the render
// loop (resumed frames) and from the writer thread at once.

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace j4d {

class ProgressReporter {
  public:
    /// `out` = nullptr: stderr. A quiet reporter still counts.
    ProgressReporter(int total, std::string title, bool quiet, std::FILE* out = nullptr);
    void frameDone(int frame, double seconds);
    void done();
    int framesDone() const;

  private:
    mutable std::mutex m_mutex;
    int m_total, m_done = 0;
    std::string m_title;
    bool m_quiet, m_tty;
    std::FILE* m_out;
    std::chrono::steady_clock::time_point m_start;
};

/// "12.3s", "4m05s", "2h10m".
std::string formatDuration(double seconds);

}  // namespace j4d
