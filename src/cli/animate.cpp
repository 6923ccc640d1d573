// animate, validate, sample, sheet and encode: the timeline side of the CLI.

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <thread>
#include <cerrno>
#include <csignal>

#include "cli/commands.h"
#include "cli/progress.h"
#include "core/error.h"
#include "io/frame_sink.h"
#include "io/image_io.h"
#include "io/video.h"
#include "render/renderer.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A bounded FIFO between the render loop and the writer thread, so memory stays flat.
template <class T>
class BoundedQueue {
  public:
    explicit BoundedQueue(size_t capacity) : m_capacity(capacity) {}
    /// False if the queue was closed (the consumer gave up).
    bool push(T v) {
        std::unique_lock lock(m_mutex);
        m_notFull.wait(lock, [&] { return m_items.size() < m_capacity || m_closed; });
        if (m_closed) return false;
        m_items.push_back(std::move(v));
        m_notEmpty.notify_one();
        return true;
    }
    std::optional<T> pop() {
        std::unique_lock lock(m_mutex);
        m_notEmpty.wait(lock, [&] { return !m_items.empty() || m_closed; });
        if (m_items.empty()) return std::nullopt;
        T v = std::move(m_items.front());
        m_items.pop_front();
        m_notFull.notify_one();
        return v;
    }
    void close() {
        std::lock_guard lock(m_mutex);
        m_closed = true;
        m_notEmpty.notify_all();
        m_notFull.notify_all();
    }

  private:
    size_t m_capacity;
    std::deque<T> m_items;
    bool m_closed = false;
    std::mutex m_mutex;
    std::condition_variable m_notFull, m_notEmpty;
};

std::vector<int> selectFrames(int count, const std::string& range, const std::string& shard) {
    int first = 0, last = count - 1;
    if (!range.empty()) {
        std::smatch m;
        static const std::regex re(R"((\d+)(?:-(\d+))?)");
        if (!std::regex_match(range, m, re))
            throw InputError(CMDLINE, "--frames", "expected A-B (inclusive) or N, got \"" + range + "\"");
        first = std::stoi(m[1]);
        last = m[2].matched ? std::stoi(m[2]) : first;
        if (first > last || last >= count)
            throw InputError(CMDLINE, "--frames",
                             fmt::format("{} is outside the timeline's frames 0-{}", range, count - 1));
    }
    int index = 0, n = 1;
    if (!shard.empty()) {
        std::smatch m;
        static const std::regex re(R"((\d+)/(\d+))");
        if (!std::regex_match(shard, m, re) || std::stoi(m[2]) < 1 || std::stoi(m[1]) >= std::stoi(m[2]))
            throw InputError(CMDLINE, "--shard", "expected I/N with 0 <= I < N, got \"" + shard + "\"");
        index = std::stoi(m[1]);
        n = std::stoi(m[2]);
    }
    std::vector<int> frames;
    for (int f = first; f <= last; ++f)
        if (f % n == index) frames.push_back(f);
    return frames;
}

Timeline loadWithSets(const std::string& file, const std::vector<std::string>& sets) {
    Timeline tl = loadTimeline(file);
    for (const auto& w : tl.warnings) std::cerr << w << "\n";
    for (size_t i = 0; i < sets.size(); ++i) applyOverride(tl.base, sets[i], int(i + 1));
    tl.base.validate();
    tl.validateAllFrames();
    return tl;
}

/// Removes the temporary files ("dir/.name.tmp-PID.ext") that killed runs left in `dir`, when
/// their process is gone; a live run's files are left alone.
int removeStaleTemporaries(const fs::path& dir) {
    static const std::regex tmpName(R"(^\..+\.tmp-(\d+)(\.[^.]+)?$)");
    int removed = 0;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return 0;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        std::smatch m;
        std::string name = e.path().filename().string();
        if (!std::regex_match(name, m, tmpName)) continue;
        pid_t pid = pid_t(std::stol(m[1]));
        if (::kill(pid, 0) == 0 || errno != ESRCH) continue;
        removed += fs::remove(e.path(), ec) ? 1 : 0;
    }
    return removed;
}

/// An 8-bit sRGB RGB frame from an image file (PNG/TIFF/JPEG as stored, EXR converted).
std::vector<uint8_t> loadRgb8(const std::string& path, int& w, int& h) {
    LoadedImage li = readImage(path);
    w = li.width;
    h = li.height;
    bool linear = fs::path(path).extension() == ".exr";
    Image img(w, h);
    std::vector<uint8_t> rgb(size_t(w) * h * 3);
    for (size_t i = 0; i < size_t(w) * h; ++i)
        for (int c = 0; c < 3; ++c) {
            float v = li.pixels[i * li.channels + size_t(std::min(c, li.channels - 1))];
            if (linear)
                img.rgba[i * 4 + c] = v;
            else
                rgb[i * 3 + c] = uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
        }
    return linear ? toSrgb8(img) : rgb;
}

VideoOptions videoOptions(const VideoFlags& f, double fps) {
    VideoOptions o;
    o.codec = f.codec;
    o.crf = f.crf;
    o.preset = f.preset;
    o.bitrate = f.bitrate;
    o.pixFmt = f.pixFmt;
    o.fps = fps;
    return o;
}

}  // namespace

int animateCommand(const AnimateArgs& a) {
    Timeline tl = loadWithSets(a.timeline, a.sets);
    std::vector<int> frames = selectFrames(tl.frameCount, a.frames, a.shard);
    const bool video = isVideoPath(a.output);
    if (!video && !isFramePattern(a.output))
        throw InputError(
            CMDLINE, "--output",
            "\"" + a.output +
                "\" is neither a video (.mp4 .mkv .webm .mov) nor a frame pattern like frames/frame_%05d.png");
    if (!video && !isImagePath(a.output))
        throw InputError(CMDLINE, "--output", "unknown image extension in \"" + a.output + "\"");
    if (video && !a.shard.empty())
        throw InputError(CMDLINE, "--shard", "shards write image sequences; join them afterwards with julia4d encode");
    std::string keep;
    if (!a.keepFrames.empty()) {
        if (!video) throw InputError(CMDLINE, "--keep-frames", "only applies to a video output");
        keep = (fs::path(a.keepFrames) / "frame_%05d.png").string();
    }
    if (video && a.resume && keep.empty())
        throw InputError(CMDLINE, "--resume", "a video can only resume from kept frames: add --keep-frames DIR");

    if (a.resume) {
        fs::path dir = fs::path(video ? keep : a.output).parent_path();
        removeStaleTemporaries(dir.empty() ? fs::path(".") : dir);
    }
    const bool passes = wantPasses(a.passes, video ? "" : a.output);
    auto sceneOf = [&](int f) { return a.preview ? previewScene(tl.frameScene(f)) : tl.frameScene(f); };
    Scene first = sceneOf(frames.front());

    std::unique_ptr<FrameSink> sink;
    VideoSink* videoSink = nullptr;
    if (video) {
        VideoOptions o = videoOptions(a.video, tl.fps);
        o.title = fs::path(a.timeline).filename().string();
        o.comment = fmt::format("julia4d {} timeline {} hash {}", JULIA4D_VERSION, o.title, tl.hashHex());
        auto vs = std::make_unique<VideoSink>(a.output, first.image.width, first.image.height, o, keep);
        videoSink = vs.get();
        sink = std::move(vs);
    } else {
        sink = std::make_unique<ImageSequenceSink>(a.output);
    }

    struct Job {
        int frame;
        Image img;
        std::vector<uint8_t> rgb;  // a kept frame, loaded instead of rendered
        double seconds;
    };
    Progress progress(int(frames.size()), fs::path(a.timeline).stem().string(), a.quiet);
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
                if (!job->rgb.empty())
                    videoSink->writeRgb(job->rgb.data());
                else
                    sink->write(job->frame, job->img);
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

    auto start = Clock::now();
    double renderSeconds = 0;
    uint64_t iterations = 0, samples = 0;
    int rendered = 0, skipped = 0;
    bool interrupted = false;
    std::exception_ptr renderError;
    try {
        for (int f : frames) {
            if (g_interrupted) {
                interrupted = true;
                break;
            }
            Job job{f, {}, {}, 0};
            if (a.resume) {
                std::string done = video ? framePath(keep, f) : framePath(a.output, f);
                if (fs::exists(done)) {
                    ++skipped;
                    if (!video) {
                        progress.frameDone(f, 0);
                        continue;
                    }
                    int w = 0, h = 0;
                    job.rgb = loadRgb8(done, w, h);
                    if (w != first.image.width || h != first.image.height)
                        throw RuntimeError(done + " has another size than this animation's frames");
                    if (!queue.push(std::move(job))) break;
                    continue;
                }
            }
            auto t = Clock::now();
            RenderStats st;
            RenderOptions opt;
            opt.threads = a.threads;
            opt.passes = passes;
            {
                std::lock_guard lock(spareMutex);
                if (!spare.empty()) {
                    job.img = std::move(spare.back());
                    spare.pop_back();
                }
            }
            renderInto(job.img, sceneOf(f), opt, &st);
            job.seconds = since(t);
            renderSeconds += job.seconds;
            iterations += st.iterations;
            samples += st.samples;
            ++rendered;
            if (!queue.push(std::move(job))) break;
        }
    } catch (...) {
        renderError = std::current_exception();
    }
    queue.close();
    writer.join();
    if (writerError) std::rethrow_exception(writerError);
    if (renderError) std::rethrow_exception(renderError);
    sink->finish();
    progress.done();
    double total = since(start);
    if (!a.statsFile.empty())
        writeFileAtomic(
            a.statsFile,
            fmt::format("{{\n  \"frames\": {},\n  \"rendered\": {},\n  \"resumed\": {},\n  \"iterations\": {},\n"
                        "  \"samples\": {},\n  \"render_seconds\": {:.6f},\n  \"write_seconds\": {:.6f},\n  "
                        "\"seconds\": {:.6f},\n"
                        "  \"width\": {},\n  \"height\": {},\n  \"interrupted\": {}\n}}\n",
                        frames.size(), rendered, skipped, iterations, samples, renderSeconds, writeSeconds, total,
                        first.image.width, first.image.height, interrupted));
    if (interrupted) {
        std::cerr << fmt::format("julia4d: interrupted after {} of {} frames; {} holds every frame finished so far\n",
                                 rendered + skipped, frames.size(), a.output);
        return 130;
    }
    return 0;
}

int validateCommand(const std::string& file) {
    if (looksLikeTimeline(file)) {
        Timeline tl = loadWithSets(file, {});
        std::cout << fmt::format("{}: ok: timeline, {} frames at {} fps, {} tracks, {}x{}\n", file, tl.frameCount,
                                 tl.fps, tl.tracks.size(), tl.base.scene.image.width, tl.base.scene.image.height);
    } else {
        SceneDoc doc = loadSceneFile(file);
        std::cout << fmt::format("{}: ok: scene, {}x{}\n", file, doc.scene.image.width, doc.scene.image.height);
    }
    return 0;
}

int sampleCommand(const std::string& file, int frame, bool preview) {
    Timeline tl = loadWithSets(file, {});
    if (frame < 0 || frame >= tl.frameCount)
        throw InputError(CMDLINE, "--frame",
                         fmt::format("{} is outside the timeline's frames 0-{}", frame, tl.frameCount - 1));
    Scene s = tl.frameScene(frame);
    if (preview) s = previewScene(s);
    std::cout << fmt::format("# {} frame {} (t = {} s)\n", file, frame, frame / tl.fps) << sceneToYaml(s);
    return 0;
}

namespace {

// A 3x5 bitmap of the digits, one row per 3-bit number, for frame labels on the contact sheet.
const uint8_t DIGITS[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
                               {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};

void drawLabel(Image& img, int x0, int y0, const std::string& text, int scale) {
    int w = int(text.size()) * 4 * scale + scale, h = 7 * scale;
    for (int y = y0; y < y0 + h && y < img.height; ++y)
        for (int x = x0; x < x0 + w && x < img.width; ++x) {
            float* p = img.pixel(x, y);
            for (int c = 0; c < 3; ++c) p[c] *= 0.25f;
        }
    for (size_t i = 0; i < text.size(); ++i) {
        int d = text[i] - '0';
        if (d < 0 || d > 9) continue;
        for (int row = 0; row < 5; ++row)
            for (int col = 0; col < 3; ++col)
                if (DIGITS[d][row] & (4 >> col))
                    for (int sy = 0; sy < scale; ++sy)
                        for (int sx = 0; sx < scale; ++sx) {
                            int x = x0 + scale + int(i) * 4 * scale + col * scale + sx,
                                y = y0 + scale + row * scale + sy;
                            if (x < img.width && y < img.height) {
                                float* p = img.pixel(x, y);
                                p[0] = p[1] = p[2] = 1.0f;
                            }
                        }
    }
}

}  // namespace

int sheetCommand(const SheetArgs& a) {
    Timeline tl = loadWithSets(a.timeline, {});
    if (a.count < 1 || a.columns < 1 || a.thumbWidth < 8)
        throw InputError(CMDLINE, "--count", "count and columns must be positive, thumb width at least 8");
    if (!isImagePath(a.output))
        throw InputError(CMDLINE, "--output", "unknown image extension in \"" + a.output + "\"");
    int count = std::min(a.count, tl.frameCount);
    const Scene& base = tl.base.scene;
    int tw = a.thumbWidth, th = std::max(8, int(std::lround(double(tw) * base.image.height / base.image.width)));
    int cols = std::min(a.columns, count), rows = (count + cols - 1) / cols, gap = 4;
    Image sheet(cols * tw + (cols + 1) * gap, rows * th + (rows + 1) * gap);
    for (size_t i = 0; i < sheet.depth.size(); ++i)
        for (int c = 0; c < 3; ++c) sheet.rgba[i * 4 + c] = 0.18f;
    Progress progress(count, "sheet", false);
    for (int i = 0; i < count; ++i) {
        int frame = count == 1 ? 0 : int(std::lround(double(i) * (tl.frameCount - 1) / (count - 1)));
        Scene s = tl.frameScene(frame);
        s.march.zResolution = std::max(64, s.march.zResolution / 4);
        s.image = {tw, th};
        RenderOptions opt;
        opt.threads = a.threads;
        opt.cancel = &g_interrupted;
        auto t = Clock::now();
        Image thumb = render(s, opt);
        int ox = gap + (i % cols) * (tw + gap), oy = gap + (i / cols) * (th + gap);
        for (int y = 0; y < th; ++y)
            for (int x = 0; x < tw; ++x) std::copy_n(thumb.pixel(x, y), 4, sheet.pixel(ox + x, oy + y));
        drawLabel(sheet, ox, oy + th - 7 * std::max(2, tw / 120), std::to_string(frame), std::max(2, tw / 120));
        progress.frameDone(frame, since(t));
    }
    writeImage(sheet, a.output);
    progress.done();
    return 0;
}

int encodeCommand(const EncodeArgs& a) {
    if (!isFramePattern(a.pattern))
        throw InputError(CMDLINE, "pattern", "\"" + a.pattern + "\" has no frame number like %05d");
    if (!isVideoPath(a.output))
        throw InputError(CMDLINE, "--output", "unknown video extension in \"" + a.output + "\" (.mp4 .mkv .webm .mov)");
    double fps = a.fps;
    int expectFirst = a.start, expectLast = -1;
    std::string provenance;
    if (!a.timeline.empty()) {
        Timeline tl = loadTimeline(a.timeline);
        fps = tl.fps;
        expectFirst = 0;
        expectLast = tl.frameCount - 1;
        provenance = fmt::format(" timeline {} hash {}", fs::path(a.timeline).filename().string(), tl.hashHex());
    }
    if (!(fps > 0)) throw InputError(CMDLINE, "--fps", "must be positive");
    // Find every file the pattern matches, then insist on an unbroken run of frame numbers.
    fs::path pat(a.pattern);
    fs::path dir = pat.parent_path().empty() ? fs::path(".") : pat.parent_path();
    std::string name = pat.filename().string();
    std::smatch m;
    static const std::regex conv(R"(%(0?)(\d*)d)");
    if (!std::regex_search(name, m, conv))
        throw InputError(CMDLINE, "pattern", "the frame number must be in the file name");
    auto quote = [](const std::string& s) {
        return std::regex_replace(s, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
    };
    std::regex fileRe(quote(m.prefix().str()) + "(\\d+)" + quote(m.suffix().str()));
    std::set<int> found;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir)) {
            std::smatch fm;
            std::string fn = e.path().filename().string();
            // The number must also be spelled the way the pattern writes it (padding).
            if (std::regex_match(fn, fm, fileRe) && framePath(name, std::stoi(fm[1])) == fn)
                found.insert(std::stoi(fm[1]));
        }
    if (found.empty()) throw RuntimeError("no frames match " + a.pattern);
    int first = expectFirst >= 0 ? expectFirst : *found.begin();
    int last = expectLast >= 0 ? expectLast : *found.rbegin();
    std::vector<int> missing;
    for (int f = first; f <= last; ++f)
        if (!found.count(f)) missing.push_back(f);
    if (!missing.empty()) {
        std::string list;
        for (size_t i = 0; i < missing.size() && i < 20; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
        if (missing.size() > 20) list += fmt::format(" and {} more", missing.size() - 20);
        throw RuntimeError(
            fmt::format("{}: {} frame(s) missing between {} and {}: {}", a.pattern, missing.size(), first, last, list));
    }
    int w = 0, h = 0;
    std::vector<uint8_t> rgb = loadRgb8(framePath(a.pattern, first), w, h);
    VideoOptions o = videoOptions(a.video, fps);
    o.title = fs::path(a.output).stem().string();
    o.comment =
        fmt::format("julia4d {} encode of {} frames {}-{}{}", JULIA4D_VERSION, a.pattern, first, last, provenance);
    VideoSink sink(a.output, w, h, o);
    Progress progress(last - first + 1, "encode", a.quiet);
    for (int f = first; f <= last; ++f) {
        if (g_interrupted) break;
        auto t = Clock::now();
        if (f != first) {
            int fw = 0, fh = 0;
            rgb = loadRgb8(framePath(a.pattern, f), fw, fh);
            if (fw != w || fh != h)
                throw RuntimeError(
                    fmt::format("{} is {}x{}, the first frame {}x{}", framePath(a.pattern, f), fw, fh, w, h));
        }
        sink.writeRgb(rgb.data());
        progress.frameDone(f, since(t));
    }
    sink.finish();
    progress.done();
    if (g_interrupted) {
        std::cerr << fmt::format("julia4d: interrupted; {} holds {} frames\n", a.output, sink.framesWritten());
        return 130;
    }
    return 0;
}

int probeCommand(const std::string& video) {
    if (!std::filesystem::exists(video)) throw InputError({video, 0, 0}, "", "no such file");
    VideoInfo v = readVideo(video);
    std::cout << fmt::format(
        "file: {}\ncodec: {}\nwidth: {}\nheight: {}\nframes: {}\nfps: {}/{}\nduration: {}\n"
        "pix_fmt: {}\ncolor_primaries: {}\ncolor_transfer: {}\ncolor_space: {}\ncolor_range: {}\n"
        "title: \"{}\"\ncomment: \"{}\"\n",
        video, v.codec, v.width, v.height, v.frames, v.fpsNum, v.fpsDen, v.duration, v.pixFmt, v.colorPrimaries,
        v.colorTransfer, v.colorSpace, v.colorRange, v.title, v.comment);
    return 0;
}

}  // namespace j4d::cli
