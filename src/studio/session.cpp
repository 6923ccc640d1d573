#include "studio/session.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <fmt/format.h>
#include <regex>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/error.h"
#include "core/input_file.h"
#include "io/image_io.h"
#include "io/image_memory.h"
#include "render/renderer.h"
#include "scene/params.h"
#include "studio/security.h"
#include "studio/source_patch.h"
#include "timeline/scene_doc.h"

extern char** environ;

namespace j4d::studio {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

std::string numberJson(double v) {
    return std::isfinite(v) ? fmt::format("{}", v) : "null";
}

std::string vecJson(const std::vector<double>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) {
        if (i) s += ',';
        s += numberJson(v[i]);
    }
    return s + "]";
}

const char* kindName(ParamKind k) {
    switch (k) {
        case ParamKind::Number:
            return "number";
        case ParamKind::Integer:
            return "integer";
        case ParamKind::Vector3:
            return "vector3";
        case ParamKind::Vector4:
            return "vector4";
        case ParamKind::Vector2:
            return "vector2";
        case ParamKind::Enum:
            return "enum";
        case ParamKind::NumberOrAuto:
            return "number_or_auto";
    }
    return "number";
}

}  // namespace

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\')
            out += '\\', out += char(c);
        else if (c < 0x20)
            out += fmt::format("\\u{:04x}", c);
        else
            out += char(c);
    }
    return out + "\"";
}

std::string sceneValuesJson(const Scene& s) {
    std::string out = "{";
    bool first = true;
    for (const auto& p : sceneParams()) {
        if (!first) out += ',';
        out += jsonString(p.path) + ":";
        first = false;
        if (p.kind == ParamKind::Enum)
            out += jsonString(getEnum(s, p));
        else if (isAuto(s, p))
            out += "\"auto\"";
        else {
            auto v = getNumeric(s, ParamTarget{&p, -1, p.path});
            out += v.size() == 1 ? numberJson(v[0]) : vecJson(v);
        }
    }
    return out + "}";
}

Session::Session(fs::path root, const std::string& file, std::string exe, int threads)
    : m_root(fs::canonical(root)), m_exe(std::move(exe)), m_threads(threads) {
    if (file.empty()) {
        m_saveName = "studio.yaml";
        recompile(EditTimeline::fromScene(Scene{}));
    } else {
        load(file, false);
    }
}

Session::~Session() {
    stopJobs();
}

std::string Session::relative(const fs::path& full) const {
    return fs::relative(full, m_root).string();
}

void Session::load(const std::string& path, bool walled) {
    // Messages name the file as given; the folder-relative names come from its real path.
    const fs::path full = fs::canonical(path);
    // Both start as a timeline: a scene becomes the base of a new one, saved next to it.
    EditTimeline next;
    std::string saveName;
    std::vector<std::string> warnings;
    if (looksLikeTimeline(path)) {
        const std::string text = readInputFile(path);
        Timeline tl = loadTimelineText(text, path);
        if (walled && !tl.base.file.empty() && !isInside(m_root, tl.base.file))
            throw PathRefused("\"" + relative(full) + "\" uses a base scene outside the folder");
        if (walled && !tl.audioFile.empty() && !isInside(m_root, tl.audioFile))
            throw PathRefused("\"" + relative(full) + "\" uses a soundtrack outside the folder");
        tl.validateAllFrames();
        warnings = tl.warnings;
        next = EditTimeline::fromTimeline(tl, text);
        next.home = full.string();
        saveName = relative(full);
    } else {
        SceneDoc doc = loadSceneFile(path);
        doc.validate();
        next = EditTimeline::fromScene(doc.scene);
        saveName = (fs::path(relative(full)).parent_path() / (full.stem().string() + "-timeline.yaml")).string();
    }
    recompile(std::move(next));
    std::lock_guard lock(m_mutex);
    m_opened = relative(full);
    m_saveName = saveName;
    m_warnings = warnings;
    m_undo.clear();
    m_redo.clear();
    m_savedVersion = m_edit.version = ++m_versions;
}

void Session::open(const std::string& rel) {
    fs::path full = resolveUnder(m_root, rel);
    if (!fs::is_regular_file(full)) throw InputError({rel, 0, 0}, "", "no such file in the folder");
    // The folder wall covers what the file pulls in: a timeline's base scene must lie inside too
    // (checked before the loader reads it, and again on what the loader did read).
    std::string text = readInputFile(full.string(), {rel, 0, 0}, "");  // as every input is read
    std::string base = baseSceneReference(text);
    if (!base.empty() && !isInside(m_root, full.parent_path() / base))
        throw PathRefused("\"" + rel + "\" names the base scene \"" + base + "\" outside the folder " +
                          m_root.string());
    load(full.string(), true);
}

void Session::recompile(EditTimeline next) {
    std::string name;
    {
        std::lock_guard lock(m_mutex);
        name = m_saveName.empty() ? "studio" : m_saveName;
    }
    auto tl = std::make_shared<const Timeline>(compileTimeline(next.toYaml(), name, next.home));
    std::lock_guard lock(m_mutex);
    m_edit = std::move(next);
    m_compiled = std::move(tl);
}

void Session::commit(EditTimeline next) {
    EditTimeline previous;
    {
        std::lock_guard lock(m_mutex);
        previous = m_edit;
        next.version = ++m_versions;
    }
    recompile(std::move(next));
    std::lock_guard lock(m_mutex);
    m_undo.push_back(std::move(previous));
    if (m_undo.size() > 200) m_undo.pop_front();
    m_redo.clear();
}

bool Session::undo() {
    EditTimeline back, current;
    {
        std::lock_guard lock(m_mutex);
        if (m_undo.empty()) return false;
        back = m_undo.back();
        current = m_edit;
    }
    recompile(back);
    std::lock_guard lock(m_mutex);
    m_undo.pop_back();
    m_redo.push_back(std::move(current));
    return true;
}

bool Session::redo() {
    EditTimeline forward, current;
    {
        std::lock_guard lock(m_mutex);
        if (m_redo.empty()) return false;
        forward = m_redo.back();
        current = m_edit;
    }
    recompile(forward);
    std::lock_guard lock(m_mutex);
    m_redo.pop_back();
    m_undo.push_back(std::move(current));
    return true;
}

std::string Session::stateJson() {
    std::lock_guard lock(m_mutex);
    std::string out = "{";
    out += "\"file\":" + jsonString(m_opened) + ",\"save\":" + jsonString(m_saveName) +
           ",\"folder\":" + jsonString(m_root.string());
    out += fmt::format(",\"fps\":{},\"frames\":{}", m_edit.fps, m_edit.frames);
    out += fmt::format(",\"dirty\":{},\"canUndo\":{},\"canRedo\":{},\"version\":{}",
                       m_edit.version != m_savedVersion, !m_undo.empty(), !m_redo.empty(), m_edit.version);
    out += ",\"tracks\":[";
    for (size_t i = 0; i < m_edit.tracks.size(); ++i) {
        const EditTrack& t = m_edit.tracks[i];
        if (i) out += ',';
        out += "{\"path\":" + jsonString(t.path) + fmt::format(",\"driven\":{}", t.driven()) + ",\"keys\":[";
        for (size_t j = 0; j < t.keys.size(); ++j) {
            const EditKey& k = t.keys[j];
            if (j) out += ',';
            out += fmt::format("{{\"frame\":{},\"interp\":\"{}\",\"value\":", k.frame, toString(k.interp));
            out += (t.isEnum ? jsonString(k.choice) : vecJson(k.value)) + "}";
        }
        out += "]}";
    }
    out += "],\"keyFrames\":" + vecJson(m_edit.keyFrames());
    out += ",\"params\":[";
    bool first = true;
    for (const auto& p : sceneParams()) {
        if (!first) out += ',';
        out += fmt::format("{{\"path\":{},\"kind\":\"{}\",\"doc\":{},\"choices\":[", jsonString(p.path),
                           kindName(p.kind), jsonString(p.doc));
        first = false;
        for (size_t i = 0; i < p.choices.size(); ++i) {
            if (i) out += ',';
            out += jsonString(p.choices[i]);
        }
        out += "]}";
    }
    out += "],\"warnings\":[";
    for (size_t i = 0; i < m_warnings.size(); ++i) {
        if (i) out += ',';
        out += jsonString(m_warnings[i]);
    }
    return out + "]}";
}

Scene Session::frameScene(int frame) {
    std::shared_ptr<const Timeline> tl;
    {
        std::lock_guard lock(m_mutex);
        tl = m_compiled;
    }
    if (frame < 0 || frame >= tl->frameCount)
        throw InputError({"studio", 0, 0}, "frame",
                         fmt::format("{} is outside the timeline's frames 0-{}", frame, tl->frameCount - 1));
    return tl->frameScene(frame);
}

std::string Session::sceneJson(int frame) {
    return fmt::format("{{\"frame\":{},\"values\":{}}}", frame, sceneValuesJson(frameScene(frame)));
}

ViewImage Session::renderView(const std::string& client, uint64_t gen, const Scene& scene, bool draft) {
    ViewImage v;
    {
        std::lock_guard lock(m_genMutex);
        auto it = m_clients.find(client);
        if (it == m_clients.end()) {
            if (m_clients.size() >= 256) {  // forget the client seen longest ago
                auto oldest = std::min_element(m_clients.begin(), m_clients.end(),
                                               [](const auto& a, const auto& b) { return a.second.used < b.second.used; });
                m_clients.erase(oldest);
            }
            it = m_clients.emplace(client, Client{}).first;
        }
        if (gen < it->second.latest)
            throw InputError({"request", 0, 0}, "gen",
                             fmt::format("stale counter {}: this page already sent {}", gen, it->second.latest));
        it->second.latest = gen;
        it->second.used = ++m_clientUses;
        if (m_currentCancel && m_currentClient == client) m_currentCancel->store(true);
    }
    std::lock_guard renderLock(m_renderMutex);
    std::atomic<bool> cancel{false};
    {
        std::lock_guard lock(m_genMutex);
        auto it = m_clients.find(client);
        if (it != m_clients.end() && gen < it->second.latest) {
            v.stale = true;
            return v;
        }
        m_currentCancel = &cancel;
        m_currentClient = client;
    }
    struct Release {
        Session* s;
        std::atomic<bool>* c;
        ~Release() {
            std::lock_guard lock(s->m_genMutex);
            if (s->m_currentCancel == c) s->m_currentCancel = nullptr;
        }
    } release{this, &cancel};
    Scene s = draft ? previewScene(scene) : scene;
    if (limitView) s = limitView(s);
    RenderOptions opt;
    opt.threads = m_threads;
    opt.cancel = &cancel;
    RenderStats st;
    auto t = Clock::now();
    Image img;
    try {
        img = render(s, opt, &st);
    } catch (const Interrupted&) {
        v.stale = true;
        return v;
    }
    v.renderMs = msSince(t);
    t = Clock::now();
    v.png = encodePng(img);
    v.encodeMs = msSince(t);
    v.width = img.width;
    v.height = img.height;
    v.iterations = st.iterations;
    v.camera = makeCamera(s.camera, s.image.width, s.image.height);
    return v;
}

std::vector<std::string> Session::setKeys(double frame, const std::vector<std::pair<std::string, std::string>>& values,
                                          Interp interp) {
    EditTimeline next;
    std::shared_ptr<const Timeline> before;
    {
        std::lock_guard lock(m_mutex);
        next = m_edit;
        before = m_compiled;
    }
    auto skipped = next.setKeys(frame, values, interp, [&](double f) { return before->evaluate(f); });
    commit(std::move(next));
    return skipped;
}

void Session::deleteKeys(double frame) {
    EditTimeline next;
    {
        std::lock_guard lock(m_mutex);
        next = m_edit;
    }
    if (!next.deleteKeys(frame)) throw InputError({"studio", 0, 0}, "frame", fmt::format("no key at frame {}", frame));
    commit(std::move(next));
}

void Session::moveKeys(double from, double to) {
    EditTimeline next;
    {
        std::lock_guard lock(m_mutex);
        next = m_edit;
    }
    if (!next.moveKeys(from, to)) throw InputError({"studio", 0, 0}, "frame", fmt::format("no key at frame {}", from));
    commit(std::move(next));
}

void Session::setLength(double fps, int frames) {
    if (!(fps > 0) || fps > 1000) throw InputError({"studio", 0, 0}, "fps", "must be in (0, 1000]");
    if (frames < 1 || frames > 10000000) throw InputError({"studio", 0, 0}, "frames", "expected a whole number >= 1");
    EditTimeline next;
    {
        std::lock_guard lock(m_mutex);
        next = m_edit;
    }
    if (fps == next.fps && frames == next.frames) return;
    if (fps != next.fps) {
        next.fpsNum = 0;  // a rate typed on the page is written as typed
        // Keys the file placed in seconds would move with the rate: they are written in frames.
        for (EditTrack& t : next.tracks)
            if (!t.keys.empty()) t.edited = true;
    }
    next.fps = fps;
    next.frames = frames;
    next.lengthEdited = true;
    commit(std::move(next));
}

std::string Session::save(const std::string& rel) {
    fs::path full = resolveUnder(m_root, rel);
    std::string ext = full.extension().string();
    if (ext != ".yaml" && ext != ".yml") throw InputError({rel, 0, 0}, "save", "a timeline is saved as .yaml or .yml");
    if (!fs::is_directory(full.parent_path()))
        throw InputError({rel, 0, 0}, "save", "no such folder inside " + m_root.string());
    EditTimeline saved;
    {
        std::lock_guard lock(m_mutex);
        saved = m_edit;
    }
    // A new timeline's soundtrack is written relative to the saved file, as a user would write it
    // (a patched file's own `audio:` is relative to its folder: relocated below, with `scene:`).
    std::string yaml =
        saved.toYaml(saved.audio.empty() ? "" : fs::relative(saved.audio, full.parent_path()).string());
    if (!saved.home.empty()) yaml = relocateReferences(yaml, fs::path(saved.home).parent_path(), full.parent_path());
    writeFileAtomic(full.string(), yaml);
    // The saved text is what later saves patch (the same edits, so undo still steps back).
    if (!saved.source.empty() || !saved.home.empty()) {
        saved.source = yaml;
        saved.home = full.string();
        saved.lengthEdited = false;
        for (EditTrack& t : saved.tracks) t.edited = false;
    }
    std::lock_guard lock(m_mutex);
    if (m_edit.version == saved.version) m_edit = std::move(saved);
    m_savedVersion = m_edit.version;
    m_saveName = relative(full);
    m_opened = m_saveName;
    return m_saveName;
}

bool Session::wouldOverwrite(const std::string& rel) {
    fs::path full = resolveUnder(m_root, rel);
    if (!fs::exists(full)) return false;
    std::lock_guard lock(m_mutex);
    return relative(full) != m_saveName && relative(full) != m_opened;
}

int Session::startVideo(const std::string& saveAs, const std::string& output, bool preview) {
    fs::path out = resolveUnder(m_root, output);
    std::string ext = out.extension().string();
    if (ext != ".mp4" && ext != ".mkv" && ext != ".webm" && ext != ".mov")
        throw InputError({output, 0, 0}, "output", "a video is .mp4, .mkv, .webm or .mov");
    std::string saved = save(saveAs);
    int total = 0;
    {
        std::lock_guard lock(m_mutex);
        total = m_edit.frames;
    }

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw RuntimeError("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    // Nothing else: the server's sockets (httplib does not mark them close-on-exec) would
    // otherwise live on in the child, holding the port and the page's connections.
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);
    std::string timelinePath = (m_root / saved).string(), outPath = out.string();
    std::vector<std::string> args = {
        m_exe, "animate", timelinePath, "-o", outPath, "--threads", std::to_string(m_threads)};
    if (preview) args.push_back("--preview");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // The server ignores SIGPIPE; the child gets the default back (ignored signals survive exec).
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGPIPE);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
    pid_t pid = -1;
    int rc = posix_spawn(&pid, m_exe.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(fds[1]);
    if (rc != 0) {
        ::close(fds[0]);
        throw RuntimeError(fmt::format("cannot start {}: {}", m_exe, std::strerror(rc)));
    }

    std::lock_guard lock(m_jobsMutex);
    VideoJob& job = m_jobs.emplace_back();
    job.id = int(m_jobs.size());
    job.timeline = saved;
    job.output = relative(out);
    job.pid = pid;
    job.total = total;
    int readFd = fds[0];
    m_jobThreads.emplace_back([this, &job, readFd, pid] {
        // animate prints one plain line per frame when stderr is not a terminal.
        static const std::regex progress(R"(frame \d+ done \((\d+)/(\d+))");
        FILE* f = ::fdopen(readFd, "r");
        char buf[4096];
        while (f && std::fgets(buf, sizeof buf, f)) {
            std::string line(buf);
            while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
            std::smatch m;
            std::lock_guard jl(m_jobsMutex);
            if (std::regex_search(line, m, progress)) job.done = std::stoi(m[1]), job.total = std::stoi(m[2]);
            if (!line.empty()) job.lastLine = line;
        }
        if (f) std::fclose(f);
        int status = 0;
        ::waitpid(pid, &status, 0);
        std::lock_guard jl(m_jobsMutex);
        job.running = false;
        job.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    });
    return job.id;
}

std::string Session::jobsJson() {
    std::lock_guard lock(m_jobsMutex);
    std::string out = "[";
    bool first = true;
    for (const VideoJob& j : m_jobs) {
        if (!first) out += ',';
        out += fmt::format(
            "{{\"id\":{},\"pid\":{},\"timeline\":{},\"output\":{},\"done\":{},\"total\":{},\"running\":{},"
            "\"exitCode\":{},\"lastLine\":{}}}",
            j.id, j.pid, jsonString(j.timeline), jsonString(j.output), j.done, j.total, j.running, j.exitCode,
            jsonString(j.lastLine));
        first = false;
    }
    return out + "]";
}

void Session::stopJobs() {
    std::vector<std::thread> threads;
    {
        std::lock_guard lock(m_jobsMutex);
        for (const VideoJob& j : m_jobs)
            if (j.running) ::kill(j.pid, SIGINT);
        threads.swap(m_jobThreads);
    }
    for (auto& t : threads) t.join();
}

}  // namespace j4d::studio
