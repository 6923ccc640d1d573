#pragma once
// The studio's "Render video" jobs: a queue that runs one job at a time, in-process, through
// the animation pipeline (the CLI hands in animate's own code path, studio/server.h), with each
// job's progress and a cancel that stops after the frame in hand and closes a playable video.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/progress.h"

namespace j4d::studio {

/// What a job renders: a saved timeline into a video (absolute paths, checked by the session).
struct VideoJobSpec {
    std::string timeline, output;
    bool preview = false;
    int threads = 0;
};

/// Renders one job, stopping after the frame in hand once `cancel` is true; `progress` makes
/// the reporter (frames counted as they finish). Returns animate's exit status (0, or 130 when
/// cancelled); an error is thrown.
using VideoRenderer = std::function<int(const VideoJobSpec& job, const std::atomic<bool>& cancel,
                                        const std::function<ProgressReporter&(int frames)>& progress)>;

class VideoQueue {
  public:
    VideoQueue() = default;
    ~VideoQueue();
    VideoQueue(const VideoQueue&) = delete;
    VideoQueue& operator=(const VideoQueue&) = delete;

    void setRenderer(VideoRenderer r);
    bool hasRenderer() const;
    /// Queues a job; `timelineName` and `outputName` are what the page shows. Returns its id.
    int add(const VideoJobSpec& spec, const std::string& timelineName, const std::string& outputName, int frames);
    /// Cancels a queued or running job; false if there is no such job or it has ended.
    bool cancel(int id);
    /// [{id, timeline, output, state: queued|running|done|failed|cancelled, done, total,
    ///   running, exitCode, message}], oldest first.
    std::string json() const;
    /// Cancels the running job (its video is closed playable), drops the queued ones, and waits.
    void stop();

  private:
    struct Job {
        int id = 0;
        VideoJobSpec spec;
        std::string timelineName, outputName;
        std::string state = "queued";
        int total = 0, exitCode = -1;
        std::string message;
        std::atomic<bool> cancel{false};
        std::optional<ProgressReporter> progress;
    };
    void run();

    mutable std::mutex m_mutex;
    std::condition_variable m_wake;
    VideoRenderer m_renderer;
    std::list<Job> m_jobs;
    bool m_stopping = false;
    std::thread m_worker;
};

}  // namespace j4d::studio
