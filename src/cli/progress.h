#pragma once
// Progress on stderr: a redrawn bar with frames per second and ETA on a terminal, one plain line
// per frame otherwise, nothing with --quiet.

#include <chrono>
#include <string>

namespace j4d::cli {

class Progress {
  public:
    Progress(int total, std::string title, bool quiet);
    void frameDone(int frame, double seconds);
    void done();

  private:
    int m_total, m_done = 0;
    std::string m_title;
    bool m_quiet, m_tty;
    std::chrono::steady_clock::time_point m_start;
};

std::string formatDuration(double seconds);

}  // namespace j4d::cli
