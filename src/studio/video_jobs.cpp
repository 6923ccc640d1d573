#include "studio/video_jobs.h"

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace j4d::studio {

VideoQueue::~VideoQueue() {
    stop();
}

void VideoQueue::setRenderer(VideoRenderer r) {
    std::lock_guard lock(m_mutex);
    m_renderer = std::move(r);
}

bool VideoQueue::hasRenderer() const {
    std::lock_guard lock(m_mutex);
    return bool(m_renderer);
}

int VideoQueue::add(const VideoJobSpec& spec, const std::string& timelineName, const std::string& outputName,
                    int frames) {
    std::lock_guard lock(m_mutex);
    if (!m_renderer) throw RuntimeError("this studio cannot render videos");
    if (m_stopping) throw RuntimeError("the studio is stopping");
    Job& j = m_jobs.emplace_back();
    j.id = int(m_jobs.size());
    j.spec = spec;
    j.timelineName = timelineName;
    j.outputName = outputName;
    j.total = frames;
    if (!m_worker.joinable()) m_worker = std::thread([this] { run(); });
    m_wake.notify_all();
    return j.id;
}

bool VideoQueue::cancel(int id) {
    std::lock_guard lock(m_mutex);
    for (Job& j : m_jobs) {
        if (j.id != id) continue;
        if (j.state == "queued") {
            j.state = "cancelled";
            j.message = "cancelled before it started";
            return true;
        }
        if (j.state == "running") {
            j.cancel = true;
            return true;
        }
        return false;
    }
    return false;
}

std::string VideoQueue::json() const {
    std::lock_guard lock(m_mutex);
    nlohmann::json out = nlohmann::json::array();
    for (const Job& j : m_jobs) {
        int done = j.progress ? j.progress->framesDone() : 0;
        out.push_back({{"id", j.id},
                       {"timeline", j.timelineName},
                       {"output", j.outputName},
                       {"state", j.state},
                       {"done", done},
                       {"total", j.total},
                       {"running", j.state == "running" || j.state == "queued"},
                       {"exitCode", j.exitCode},
                       {"message", j.message}});
    }
    return out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void VideoQueue::run() {
    std::unique_lock lock(m_mutex);
    for (;;) {
        Job* next = nullptr;
        m_wake.wait(lock, [&] {
            if (m_stopping) return true;
            for (Job& j : m_jobs)
                if (j.state == "queued") return next = &j, true;
            return false;
        });
        if (m_stopping) return;
        Job& j = *next;
        j.state = "running";
        VideoRenderer render = m_renderer;
        lock.unlock();
        int status = -1;
        std::string message;
        try {
            status = render(j.spec, j.cancel, [&](int frames) -> ProgressReporter& {
                std::lock_guard l(m_mutex);
                j.total = frames;
                return j.progress.emplace(frames, "video", true);
            });
        } catch (const std::exception& e) {
            message = e.what();
        }
        lock.lock();
        j.exitCode = status;
        j.message = message;
        j.state = status == 0 ? "done" : j.cancel ? "cancelled" : "failed";
    }
}

void VideoQueue::stop() {
    std::thread worker;
    {
        std::lock_guard lock(m_mutex);
        m_stopping = true;
        for (Job& j : m_jobs) {
            if (j.state == "running") j.cancel = true;
            if (j.state == "queued") j.state = "cancelled", j.message = "the studio stopped";
        }
        worker.swap(m_worker);
    }
    m_wake.notify_all();
    if (worker.joinable()) worker.join();
}

}  // namespace j4d::studio
