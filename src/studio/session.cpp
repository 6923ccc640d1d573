#include "studio/session.h"

#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "core/error.h"
#include "core/frame_limits.h"
#include "core/input_file.h"
#include "core/parallel.h"
#include "io/audio_decode.h"
#include "io/image_io.h"
#include "io/image_memory.h"
#include "io/video.h"
#include "render/renderer.h"
#include "render/tiles.h"
#include "scene/params.h"
#include "studio/security.h"
#include "studio/source_patch.h"
#include "timeline/scene_doc.h"

namespace j4d::studio {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

/// A number for the page: JSON has no NaN or infinity, so those are null.
nlohmann::json numberJson(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json vecJson(const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(numberJson(x));
    return a;
}

/// Text for the page, invalid UTF-8 replaced rather than thrown on.
std::string dump(const nlohmann::json& j) {
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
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

/// The image's bytes for the page. A PNG is stored, unfiltered: on loopback the bytes cost less
/// than deflating them. The raw pixels are the PNG's bytes (the same dithered sRGB) with alpha,
/// their rows encoded on the render's threads (each row's bytes are its own arithmetic).
void encodeView(const Image& img, Session::Encoding encoding, ViewImage& v, int threads) {
    if (encoding == Session::Encoding::Png) {
        v.png = encodePng(img, PngCompression::zlib(0));
        return;
    }
    const size_t w = size_t(img.width);
    v.rgba.resize(w * size_t(img.height) * 4);
    onThreads(threads, [&] {
        parallelRanges(0, size_t(img.height), 8, [&](size_t y0, size_t y1) {
            for (size_t y = y0; y < y1; ++y) {
                // The row's RGB bytes into its RGBA bytes, spread to RGBA in place from the last
                // pixel back (pixel i moves from 3i to 4i, never over a pixel still to move).
                unsigned char* p = v.rgba.data() + y * w * 4;
                toSrgb8Row(img, int(y), p);
                for (size_t i = w; i-- > 0;) {
                    const unsigned char r = p[i * 3], g = p[i * 3 + 1], b = p[i * 3 + 2];
                    p[i * 4] = r, p[i * 4 + 1] = g, p[i * 4 + 2] = b, p[i * 4 + 3] = 255;
                }
            }
        });
    });
}

}  // namespace

std::string jsonString(const std::string& s) {
    return dump(nlohmann::json(s));
}

nlohmann::json sceneValues(const Scene& s) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& p : sceneParams()) {
        if (p.kind == ParamKind::Enum)
            out[p.path] = getEnum(s, p);
        else if (isAuto(s, p))
            out[p.path] = "auto";
        else {
            auto v = getNumeric(s, ParamTarget{&p, -1, p.path});
            out[p.path] = v.size() == 1 ? numberJson(v[0]) : vecJson(v);
        }
    }
    return out;
}

std::string sceneValuesJson(const Scene& s) {
    return dump(sceneValues(s));
}

std::string cameraJson(const Camera& c) {
    auto v = [](const Vec4& a) { return vecJson({a.x, a.y, a.z, a.w}); };
    return dump({{"right", v(c.right)}, {"up", v(c.up)}, {"forward", v(c.forward)}});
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
        // A page's file is walled in on the parsed `scene:` and `audio:`, before either is opened.
        Timeline tl = walled ? loadTimelineText(text, path, decodeAudioMono,
                                                [this](const std::string& p, const SourceLoc& at, const std::string& key) {
                                                    checkReference(m_root, p, at, key);
                                                })
                             : loadTimelineText(text, path, decodeAudioMono);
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
    if (hasHiddenPart(fs::path(rel)) || hasHiddenPart(fs::relative(full, m_root)))
        throw PathRefused("\"" + rel + "\": hidden files and folders are not opened");
    if (!fs::is_regular_file(full)) throw InputError({rel, 0, 0}, "", "no such file in the folder");
    // The folder wall covers what the file pulls in: load() checks a timeline's base scene and
    // soundtrack on the parsed values, before the loader opens them.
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
    nlohmann::json tracks = nlohmann::json::array();
    for (const EditTrack& t : m_edit.tracks) {
        nlohmann::json keys = nlohmann::json::array();
        for (const EditKey& k : t.keys)
            keys.push_back({{"frame", k.frame},
                            {"interp", toString(k.interp)},
                            {"value", t.isEnum ? nlohmann::json(k.choice) : vecJson(k.value)}});
        tracks.push_back({{"path", t.path}, {"driven", t.driven()}, {"keys", std::move(keys)}});
    }
    nlohmann::json params = nlohmann::json::array();
    for (const auto& p : sceneParams())
        params.push_back({{"path", p.path}, {"kind", kindName(p.kind)}, {"doc", p.doc}, {"choices", p.choices}});
    nlohmann::json out = {{"file", m_opened},
                          {"save", m_saveName},
                          {"folder", m_root.string()},
                          {"fps", m_edit.fps},
                          {"frames", m_edit.frames},
                          {"dirty", m_edit.version != m_savedVersion},
                          {"canUndo", !m_undo.empty()},
                          {"canRedo", !m_redo.empty()},
                          {"version", m_edit.version},
                          {"tracks", std::move(tracks)},
                          {"keyFrames", vecJson(m_edit.keyFrames())},
                          {"params", std::move(params)},
                          {"warnings", m_warnings}};
    return dump(out);
}

Scene Session::frameScene(int frame) {
    return compiledFrame(frame)->frameScene(frame);
}

std::shared_ptr<const Timeline> Session::compiledFrame(int frame) {
    std::shared_ptr<const Timeline> tl;
    {
        std::lock_guard lock(m_mutex);
        tl = m_compiled;
    }
    if (frame < 0 || frame >= tl->frameCount)
        throw InputError({"studio", 0, 0}, "frame",
                         fmt::format("{} is outside the timeline's frames 0-{}", frame, tl->frameCount - 1));
    return tl;
}

std::pair<Scene, Session::SceneAt> Session::frameScenes(int frame) {
    // One compiled timeline for the frame and its shutter (an edit may replace m_compiled meanwhile).
    std::shared_ptr<const Timeline> tl = compiledFrame(frame);
    return {tl->frameScene(frame), [tl, frame](double offset) { return tl->frameScene(double(frame) + offset); }};
}

ViewImage Session::renderFrame(const std::string& client, uint64_t gen, int frame, Quality quality) {
    auto [scene, sceneAt] = frameScenes(frame);
    return renderView(client, gen, scene, quality, {}, Encoding::Png, 0, sceneAt);
}

std::string Session::sceneJson(int frame) {
    return dump({{"frame", frame}, {"values", sceneValues(frameScene(frame))}});
}

void Session::claimView(const std::string& client, uint64_t gen) {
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
    if (m_currentCancel && m_currentClient == client) {
        m_currentCancel->store(true);
        m_stepWake.notify_all();  // a render waiting for the page's go stops waiting
    }
}

bool Session::continueView(const std::string& client, uint64_t gen) {
    std::lock_guard lock(m_genMutex);
    auto it = m_clients.find(client);
    if (it == m_clients.end() || it->second.latest != gen) return false;
    m_goClient = client;
    m_goGen = gen;
    m_stepWake.notify_all();
    return true;
}

ViewImage Session::renderView(const std::string& client, uint64_t gen, const Scene& scene, Quality quality,
                              const StepFn& first, Encoding encoding, int waitMs, SceneAt sceneAt) {
    ViewImage v;
    claimView(client, gen);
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
    Scene s = quality == Quality::Draft ? previewScene(scene) : scene;
    if (quality == Quality::First) s.image.samples = 1;
    if (limitView) s = limitView(s);
    RenderOptions opt;
    opt.threads = m_threads;
    opt.cancel = &cancel;
    if (quality == Quality::Full && sceneAt) opt.sceneAt = sceneAt;  // motion blur: the shutter's scenes
    if (opt.sceneAt && limitView) opt.sceneAt = [this, &sceneAt](double dt) { return limitView(sceneAt(dt)); };
    RenderStats st;
    const Camera camera = makeCamera(s.camera, s.image.width, s.image.height);
    auto t = Clock::now();
    double stepMs = 0;  // spent handing the first step over, not rendering
    if (first && quality == Quality::Full)
        opt.onCentre = [&](const Image& centre) {
            auto handed = Clock::now();
            ViewImage f;
            f.renderMs = msSince(t);
            encodeView(centre, encoding, f, m_threads);
            f.encodeMs = msSince(handed);
            f.width = centre.width;
            f.height = centre.height;
            f.camera = camera;
            first(f);
            if (waitMs > 0) {
                std::unique_lock lock(m_genMutex);
                m_stepWake.wait_for(lock, std::chrono::milliseconds(waitMs), [&] {
                    return cancel.load() || (m_goClient == client && m_goGen == gen);
                });
            }
            stepMs = msSince(handed);
        };
    Image& img = m_view;
    try {
        renderInto(img, s, opt, &st);
    } catch (const Interrupted&) {
        v.stale = true;
        return v;
    }
    v.renderMs = msSince(t) - stepMs;
    t = Clock::now();
    encodeView(img, encoding, v, m_threads);
    v.encodeMs = msSince(t);
    v.width = img.width;
    v.height = img.height;
    v.iterations = st.iterations;
    v.camera = camera;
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
    if (!(fps > 0) || fps > MAX_FPS) throw InputError({"studio", 0, 0}, "fps", fmt::format("must be in (0, {}]", MAX_FPS));
    if (frames < 1 || frames > MAX_FRAMES)
        throw InputError({"studio", 0, 0}, "frames", fmt::format("expected a whole number from 1 to {}", MAX_FRAMES));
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
    if (hasHiddenPart(fs::path(rel)) || hasHiddenPart(fs::relative(full, m_root)))
        throw PathRefused("\"" + rel + "\": hidden files and folders are not written");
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
    if (hasHiddenPart(fs::path(output)) || hasHiddenPart(fs::relative(out, m_root)))
        throw PathRefused("\"" + output + "\": hidden files and folders are not written");
    std::string ext = out.extension().string();
    if (!isVideoPath(output))
        throw InputError({output, 0, 0}, "output", "a video is one of " + videoExtensionList());
    if (!m_videos.hasRenderer()) throw RuntimeError("this studio cannot render videos");
    std::string saved = save(saveAs);
    int total = 0;
    {
        std::lock_guard lock(m_mutex);
        total = m_edit.frames;
    }
    VideoJobSpec spec{(m_root / saved).string(), out.string(), preview, m_threads};
    return m_videos.add(spec, saved, relative(out), total);
}

void Session::cancelVideo(int id) {
    if (!m_videos.cancel(id)) throw InputError({"studio", 0, 0}, "job", fmt::format("no queued or running job {}", id));
}

std::string Session::jobsJson() {
    return m_videos.json();
}

void Session::stopJobs() {
    m_videos.stop();
}

}  // namespace j4d::studio
