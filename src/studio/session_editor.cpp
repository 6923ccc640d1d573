// The session's side of the graph editor, the track list and the soundtrack view: the timeline's
// tracks in full, their values at every frame as the compiled timeline evaluates them (the page
// draws these samples and never interpolates on its own), the waveform and band envelopes.

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/audio_decode.h"
#include "scene/params.h"
#include "studio/session.h"

namespace j4d::studio {

namespace fs = std::filesystem;

namespace {

/// At most this many samples per curve and waveform: a long timeline is drawn at a stride.
constexpr int MAX_SAMPLES = 4000;

nlohmann::json finite(const std::vector<double>& v) {
    auto a = nlohmann::json::array();
    for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    return a;
}

/// Frames 0 .. last (the last frame or key, whichever is later), at most MAX_SAMPLES of them.
std::vector<int> sampleFrames(int last) {
    const int stride = std::max(1, (last + MAX_SAMPLES) / MAX_SAMPLES);
    std::vector<int> f;
    for (int i = 0; i <= last; i += stride) f.push_back(i);
    if (f.back() != last) f.push_back(last);
    return f;
}

}  // namespace

void Session::edit(const std::function<void(EditTimeline&)>& change) {
    EditTimeline next;
    {
        std::lock_guard lock(m_mutex);
        next = m_edit;
    }
    change(next);
    commit(std::move(next));
}

std::string Session::tracksJson() {
    std::lock_guard lock(m_mutex);
    nlohmann::json out;
    out["fps"] = m_edit.fps;
    out["frames"] = m_edit.frames;
    out["audio"] = m_edit.audio.empty() ? nlohmann::json(nullptr)
                                        : nlohmann::json(fs::path(m_edit.audio).filename().string());
    auto tracks = nlohmann::json::array();
    for (const EditTrack& t : m_edit.tracks) {
        nlohmann::json j;
        j["path"] = t.path;
        auto target = resolveParam(t.path);
        j["width"] = target ? targetWidth(*target) : 0;
        j["components"] = nlohmann::json::array();
        if (target && target->component < 0 && target->param->kind != ParamKind::Enum)
            j["components"] = std::vector<std::string>(target->param->choices.begin(), target->param->choices.end());
        j["form"] = !t.expr.empty() ? "expr" : t.isAudio ? "audio" : t.isEnum ? "choice" : "keys";
        auto keys = nlohmann::json::array();
        for (const EditKey& k : t.keys) {
            nlohmann::json kj = {{"frame", k.frame}, {"interp", toString(t.isEnum ? Interp::Step : k.interp)}};
            kj["value"] = t.isEnum ? nlohmann::json(k.choice) : finite(k.value);
            kj["in"] = finite(k.in);
            kj["out"] = finite(k.out);
            keys.push_back(std::move(kj));
        }
        j["keys"] = std::move(keys);
        j["expr"] = t.expr;
        j["add"] = t.add;
        if (t.isAudio)
            j["audio"] = {{"band", {t.band.lo, t.band.hi}},
                          {"attack", t.band.attack},
                          {"release", t.band.release},
                          {"range", {finite(t.audioLo), finite(t.audioHi)}}};
        tracks.push_back(std::move(j));
    }
    out["tracks"] = std::move(tracks);
    return out.dump();
}

std::string Session::curvesJson() {
    std::shared_ptr<const Timeline> tl;
    {
        std::lock_guard lock(m_mutex);
        tl = m_compiled;
    }
    int last = tl->frameCount - 1;
    for (const Track& t : tl->tracks)
        for (const Keyframe& k : t.keys) last = std::max(last, int(std::ceil(std::min(k.time, 1e7))));
    const std::vector<int> frames = sampleFrames(last);
    nlohmann::json out;
    out["frames"] = frames;
    nlohmann::json curves = nlohmann::json::object();
    for (const Track& t : tl->tracks) {
        if (t.target.param->kind == ParamKind::Enum) continue;
        // One list per component, so the page draws each as a curve over the frames.
        std::vector<nlohmann::json> comps(size_t(targetWidth(t.target)), nlohmann::json::array());
        for (int f : frames) {
            std::vector<double> v;
            try {
                v = t.valueAt(f, tl->varsAt(f));
            } catch (const InputError&) {  // a formula past the timeline's end may be non-finite
            }
            for (size_t c = 0; c < comps.size(); ++c)
                comps[c].push_back(c < v.size() && std::isfinite(v[c]) ? nlohmann::json(v[c]) : nlohmann::json(nullptr));
        }
        curves[t.target.path] = comps;
    }
    out["curves"] = std::move(curves);
    return out.dump();
}

std::string Session::soundtrack() {
    std::lock_guard lock(m_mutex);
    return m_edit.audio;
}

std::string Session::audioJson() {
    std::shared_ptr<const Timeline> tl;
    std::string file;
    std::shared_ptr<const AudioClip> clip;
    {
        std::lock_guard lock(m_mutex);
        tl = m_compiled;
        file = m_edit.audio;
        if (file == m_clipFile) clip = m_clip;
    }
    nlohmann::json out;
    out["fps"] = tl->fps;
    out["frames"] = tl->frameCount;
    if (file.empty()) {
        out["audio"] = nullptr;
        return out.dump();
    }
    if (!clip) {  // decoded once per soundtrack (the loader keeps only the envelopes)
        clip = std::make_shared<const AudioClip>(decodeAudioMono(file));
        std::lock_guard lock(m_mutex);
        m_clip = clip;
        m_clipFile = file;
    }
    out["audio"] = fs::path(file).filename().string();
    out["duration"] = clip->duration();
    out["rate"] = clip->rate;
    // The waveform as min and max over equal pieces of the timeline's time (finer than its
    // frames: a 20-frame timeline still shows the sound's shape).
    const double seconds = tl->frameCount / tl->fps;
    const int pieces = std::clamp(tl->frameCount * 4, 800, MAX_SAMPLES);
    const double dt = seconds / pieces;
    auto lo = nlohmann::json::array(), hi = nlohmann::json::array();
    const size_t n = clip->samples.size();
    for (int i = 0; i < pieces; ++i) {
        size_t a = std::min(n, size_t(i * dt * clip->rate)), b = std::min(n, size_t((i + 1) * dt * clip->rate));
        float mn = 0, mx = 0;
        for (size_t k = a; k < b; ++k) mn = std::min(mn, clip->samples[k]), mx = std::max(mx, clip->samples[k]);
        lo.push_back(mn);
        hi.push_back(mx);
    }
    out["waveSeconds"] = dt;  // each piece's length
    out["waveMin"] = std::move(lo);
    out["waveMax"] = std::move(hi);
    // Each audio track's envelope (0..1) at the frames sampled.
    const std::vector<int> frames = sampleFrames(std::max(0, tl->frameCount - 1));
    out["envFrames"] = frames;
    nlohmann::json env = nlohmann::json::object();
    for (const Track& t : tl->tracks)
        if (t.isAudio) {
            std::vector<double> e;
            for (int f : frames) e.push_back(f < int(t.envelope.size()) ? t.envelope[size_t(f)] : 0.0);
            env[t.target.path] = {{"band", {t.band.lo, t.band.hi}}, {"envelope", e}};
        }
    out["envelopes"] = std::move(env);
    return out.dump();
}

}  // namespace j4d::studio
