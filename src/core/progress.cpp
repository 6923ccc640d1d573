#include "core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

namespace j4d {

std::string formatDuration(double s) {
    if (s < 60) return fmt::format("{:.1f}s", s);
    int t = int(s + 0.5);
    if (t < 3600) return fmt::format("{}m{:02d}s", t / 60, t % 60);
    return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
}

ProgressReporter::ProgressReporter(int total, std::string title, bool quiet, std::FILE* out)
    : m_total(total),
      m_title(std::move(title)),
      m_quiet(quiet),
      m_out(out ? out : stderr),
      m_start(std::chrono::steady_clock::now()) {
    m_tty = ::isatty(::fileno(m_out));
}

int ProgressReporter::framesDone() const {
    std::lock_guard lock(m_mutex);
    return m_done;
}

void ProgressReporter::frameDone(int frame, double seconds) {
    std::lock_guard lock(m_mutex);
    ++m_done;
    if (m_quiet) return;
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    double fps = elapsed > 0 ? m_done / elapsed : 0;
    double eta = fps > 0 ? (m_total - m_done) / fps : 0;
    if (m_tty) {
        const int width = 30;
        int filled = m_total ? width * m_done / m_total : width;
        std::string bar = std::string(size_t(filled), '#') + std::string(size_t(width - filled), '-');
        fmt::print(m_out, "\r{} [{}] {}/{} {:.2f} fps ETA {}   ", m_title, bar, m_done, m_total, fps,
                   formatDuration(eta));
        if (m_done == m_total) fmt::print(m_out, "\n");
    } else {
        fmt::print(m_out, "{}: frame {} done ({}/{}, {:.2f} s, ETA {})\n", m_title, frame, m_done, m_total, seconds,
                   formatDuration(eta));
    }
    std::fflush(m_out);
}

void ProgressReporter::done() {
    std::lock_guard lock(m_mutex);
    if (m_quiet) return;
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    if (m_tty && m_done != m_total) fmt::print(m_out, "\n");
    fmt::print(m_out, "{}: {} frames in {}\n", m_title, m_done, formatDuration(elapsed));
    std::fflush(m_out);
}

}  // namespace j4d
