#include "pipeline/animation.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/bounded_queue.h"
#include "core/interrupt.h"
#include "io/image_io.h"
#include "render/renderer.h"

namespace j4d {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A whole decimal number in [0, limit], or -1.
long long parseCount(std::string_view s, long long limit) {
    if (s.empty() || s.size() > 12) return -1;
    long long v = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0 || v > limit) return -1;
    return v;
}

}  // namespace

std::vector<int> selectFrames(int count, const std::string& range, const std::string& shard, const SourceLoc& where) {
    long long first = 0, last = count - 1;
    if (!range.empty()) {
        size_t dash = range.find('-');
        first = parseCount(std::string_view(range).substr(0, dash), MAX_FRAME_NUMBER);
        last =
            dash == std::string::npos ? first : parseCount(std::string_view(range).substr(dash + 1), MAX_FRAME_NUMBER);
        if (first < 0 || last < 0)
            throw InputError(
                where, "--frames",
                fmt::format("expected A-B (inclusive) or N with numbers 0-{}, got \"{}\"", MAX_FRAME_NUMBER, range));
        if (first > last || last >= count)
            throw InputError(where, "--frames",
                             fmt::format("{} is outside the timeline's frames 0-{}", range, count - 1));
    }
    long long index = 0, n = 1;
    if (!shard.empty()) {
        size_t slash = shard.find('/');
        index =
            slash == std::string::npos ? -1 : parseCount(std::string_view(shard).substr(0, slash), MAX_FRAMES);
        n = slash == std::string::npos ? -1
                                       : parseCount(std::string_view(shard).substr(slash + 1), MAX_FRAMES);
        if (index < 0 || n < 1 || index >= n)
            throw InputError(where, "--shard",
                             fmt::format("expected I/N with 0 <= I < N <= {}, got \"{}\"", MAX_FRAMES, shard));
    }
    std::vector<int> frames;
    // The first f >= first with f mod n = index, then every n-th.
    long long f = first + ((index - first % n) + n) % n;
    for (; f <= last; f += n) frames.push_back(int(f));
    return frames;
}

Scene animationFrameScene(const Timeline& tl, int frame, bool preview) {
    return preview ? previewScene(tl.frameScene(frame)) : tl.frameScene(frame);
}

std::function<Scene(double)> animationSceneAt(const Timeline& tl, int frame, bool preview) {
    return [&tl, frame, preview](double offset) {
        Scene s = tl.frameScene(double(frame) + offset);
        return preview ? previewScene(s) : s;
    };
}

void requireFixedFrameSize(const Timeline& tl) {
    for (const Track& t : tl.tracks) {
        const std::string& p = t.target.path;
        if (p == "image.width" || p == "image.height" || p == "image")
            throw InputError(t.loc, p,
                             "a video has one frame size: this track changes it (render an image sequence, "
                             "or remove the track)");
    }
}

AnimationStats renderAnimation(const Timeline& tl, const std::vector<int>& frames, FrameSink& sink,
                               const AnimationOptions& a, ProgressReporter& progress) {
    AnimationStats stats;
    stats.frames = int(frames.size());
    std::FILE* notes = a.notes ? a.notes : stderr;
    auto start = Clock::now();
    if (frames.empty()) {
        sink.finish();
        return stats;
    }
    Scene first = animationFrameScene(tl, frames.front(), a.preview);
    stats.width = first.image.width;
    stats.height = first.image.height;

    struct Job {
        int frame = 0;
        Image img;
        std::vector<uint8_t> rgb;  // a resumed frame
        bool existing = false;
        double seconds = 0;
    };
    BoundedQueue<Job> queue(2);
    // Written frames' buffers go back to the renderer: fresh memory costs page faults.
    std::mutex spareMutex;
    std::vector<Image> spare;
    std::exception_ptr writerError;
    double writeSeconds = 0;
    std::thread writer([&] {
        while (auto job = queue.pop()) {
            try {
                auto t = Clock::now();
                if (job->existing)
                    sink.writeExisting(job->frame, job->rgb);
                else
                    sink.write(job->frame, job->img);
                writeSeconds += since(t);
                {
                    std::lock_guard lock(spareMutex);
                    spare.push_back(std::move(job->img));
                }
                progress.frameDone(job->frame, job->seconds);
            } catch (...) {
                writerError = std::current_exception();
                queue.close();
                return;
            }
        }
    });

    std::exception_ptr renderError;
    try {
        for (int f : frames) {
            if (a.cancel && a.cancel->load()) {
                stats.interrupted = true;
                break;
            }
            Job job;
            job.frame = f;
            if (!a.resumePattern.empty()) {
                std::string done = framePath(a.resumePattern, f);
                std::error_code ec;
                if (std::filesystem::exists(done, ec)) {
                    Scene s = animationFrameScene(tl, f, a.preview);
                    std::string why;
                    if (sink.needsExistingPixels()) {
                        try {
                            int w = 0, h = 0;
                            job.rgb = loadRgb8(done, w, h, s.image.width, s.image.height);
                        } catch (const RuntimeError& e) {
                            why = e.what();
                        }
                    } else {
                        why = checkImage(done, s.image.width, s.image.height);
                        if (!why.empty()) why = done + ": " + why;
                    }
                    if (why.empty()) {
                        ++stats.resumed;
                        job.existing = true;
                        if (!queue.push(std::move(job))) break;
                        continue;
                    }
                    ++stats.rerendered;
                    fmt::print(notes, "julia4d: note: rendering frame {} again: {}\n", f, why);
                    std::fflush(notes);
                }
            }
            auto t = Clock::now();
            RenderStats st;
            RenderOptions opt;
            opt.threads = a.threads;
            opt.passes = a.passes;
            opt.sceneAt = animationSceneAt(tl, f, a.preview);
            opt.cancel = a.cancelFrame;
            {
                std::lock_guard lock(spareMutex);
                if (!spare.empty()) {
                    job.img = std::move(spare.back());
                    spare.pop_back();
                }
            }
            try {
                renderInto(job.img, animationFrameScene(tl, f, a.preview), opt, &st);
            } catch (const Interrupted&) {
                if (!(a.cancelFrame && a.cancelFrame->load())) throw;
                stats.interrupted = true;
                break;
            }
            job.seconds = since(t);
            stats.renderSeconds += job.seconds;
            stats.iterations += st.iterations;
            stats.samples += st.samples;
            ++stats.rendered;
            if (!queue.push(std::move(job))) break;
        }
    } catch (...) {
        renderError = std::current_exception();
    }
    queue.close();
    writer.join();
    if (writerError) std::rethrow_exception(writerError);
    if (renderError) std::rethrow_exception(renderError);
    {
        // What is whole is written out (a video's encoder flush and trailer) before the
        // interrupt's watchdog may end the process.
        OrderlyStop orderly;
        sink.finish();
    }
    stats.writeSeconds = writeSeconds;
    stats.seconds = since(start);
    return stats;
}

std::string animationStatsJson(const AnimationStats& s) {
    auto micro = [](double seconds) { return std::round(seconds * 1e6) / 1e6; };
    const nlohmann::ordered_json j = {{"frames", s.frames},
                                      {"rendered", s.rendered},
                                      {"resumed", s.resumed},
                                      {"rerendered", s.rerendered},
                                      {"iterations", s.iterations},
                                      {"samples", s.samples},
                                      {"render_seconds", micro(s.renderSeconds)},
                                      {"write_seconds", micro(s.writeSeconds)},
                                      {"seconds", micro(s.seconds)},
                                      {"width", s.width},
                                      {"height", s.height},
                                      {"interrupted", s.interrupted}};
    return j.dump(2) + "\n";
}

}  // namespace j4d
