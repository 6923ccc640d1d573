#include "studio/edit_timeline.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>

#include "core/error.h"
#include "core/frame_limits.h"
#include "io/audio_decode.h"
#include "scene/params.h"
#include "studio/source_patch.h"
#include "timeline/scene_doc.h"
#include "timeline/yaml_writer.h"

namespace j4d::studio {

namespace {

const SourceLoc STUDIO{"studio", 0, 0};

/// One number, or a flow list of them, through the one YAML writer.
std::string numbers(const std::vector<double>& v) {
    return v.size() == 1 ? yamlNumber(v[0]) : yamlList(v);
}

/// Replaces every occurrence of `from` in s with `to`.
std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

/// One formula, or a list of them (one per component of a vector key).
std::string formulas(const std::vector<std::string>& f, bool list) {
    if (!list) return yamlQuoted(f[0]);
    std::string s = "[";
    for (size_t i = 0; i < f.size(); ++i) s += (i ? ", " : "") + yamlQuoted(f[i]);
    return s + "]";
}

}  // namespace

std::string yamlQuoted(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\')
            out += '\\', out += char(c);
        else if (c < 0x20 || c == 0x7f)
            out += fmt::format("\\x{:02x}", c);
        else
            out += char(c);
    }
    return out + "\"";
}

std::string yamlPathText(const std::string& s) {
    const bool plain = !s.empty() && s[0] != '-' && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '/' || c == '_' || c == '-';
    });
    return plain ? s : yamlQuoted(s);
}

void applyRequestLine(SceneDoc& doc, const std::string& key, const std::string& value, int line) {
    try {
        applyOverride(doc, key + "=" + value, line);
    } catch (const InputError& e) {
        throw InputError({"request", line, e.loc().line > 0 ? e.loc().column : 0}, e.key(), e.message());
    }
    // Where the value came from, for validate()'s messages too.
    const std::string setName = "--set " + std::to_string(line);
    for (auto& [path, loc] : doc.locs)
        if (loc.file == setName) loc = {"request", line, loc.line > 0 ? loc.column : 0};
}

Interp parseInterpName(const std::string& name) {
    for (Interp i : {Interp::Step, Interp::Linear, Interp::Smooth, Interp::Ease, Interp::Bezier})
        if (name == toString(i)) return i;
    throw InputError(STUDIO, "interp", "unknown interp \"" + name + "\": use step, linear, smooth, ease or bezier");
}

EditTimeline EditTimeline::fromTimeline(const Timeline& tl, std::string source) {
    EditTimeline e;
    e.source = std::move(source);
    if (!tl.audioFile.empty()) e.audio = std::filesystem::absolute(tl.audioFile).lexically_normal().string();
    e.base = tl.base.scene;
    e.fps = tl.fps;
    e.fpsNum = tl.fpsNum;
    e.fpsDen = tl.fpsDen;
    e.frames = tl.frameCount;
    for (const Track& t : tl.tracks) {
        EditTrack et;
        et.path = t.target.path;
        et.isEnum = t.target.param->kind == ParamKind::Enum;
        for (const auto& x : t.expr) et.expr.push_back(x->text());
        for (const auto& x : t.add) et.add.push_back(x->text());
        et.isAudio = t.isAudio;
        et.band = t.band;
        et.audioLo = t.audioLo;
        et.audioHi = t.audioHi;
        for (size_t i = 0; i < t.keys.size(); ++i) {
            const Keyframe& k = t.keys[i];
            EditKey ek{
                k.time, et.isEnum ? std::vector<double>{} : k.value, et.isEnum ? t.enumValues[i] : "", k.interp, k.in,
                k.out};
            et.keys.push_back(std::move(ek));
        }
        e.tracks.push_back(std::move(et));
    }
    return e;
}

EditTimeline EditTimeline::fromScene(const Scene& s, double fps, int frames) {
    EditTimeline e;
    e.base = s;
    e.fps = fps;
    e.frames = frames;
    return e;
}

std::string trackKeysYaml(const EditTrack& t, int indent) {
    const std::string pad(size_t(indent), ' ');
    std::string out;
    for (const EditKey& k : t.keys) {
        std::vector<std::pair<std::string, std::string>> fields = {
            {"frame", yamlNumber(k.frame)},
            {"value", t.isEnum ? k.choice : numbers(k.value)},
            {"interp", toString(t.isEnum ? Interp::Step : k.interp)}};
        if (!k.out.empty()) fields.emplace_back("out", numbers(k.out));
        if (!k.in.empty()) fields.emplace_back("in", numbers(k.in));
        out += pad + "- " + yamlFlowMap(fields) + "\n";
    }
    return out;
}

std::string trackYaml(const EditTrack& t, const std::string& name, int indent) {
    const std::string pad(size_t(indent), ' ');
    // A whole vector key takes a list of formulas; a number or one component takes one.
    const auto target = resolveParam(t.path);
    const bool list = target && targetWidth(*target) > 1;
    const std::string add = t.add.empty() ? "" : ", add: " + formulas(t.add, list);
    if (!t.expr.empty()) return pad + name + ": {expr: " + formulas(t.expr, list) + add + "}\n";
    if (t.isAudio)
        return pad + name +
               fmt::format(": {{audio: {{band: [{}, {}], attack: {}, release: {}, range: [{}, {}]}}{}}}\n",
                           yamlNumber(t.band.lo), yamlNumber(t.band.hi), yamlNumber(t.band.attack),
                           yamlNumber(t.band.release), numbers(t.audioLo), numbers(t.audioHi), add);
    if (t.add.empty()) return pad + name + ":\n" + trackKeysYaml(t, indent + 2);
    return pad + name + ":\n" + pad + "  add: " + formulas(t.add, list) + "\n" + pad + "  keys:\n" +
           trackKeysYaml(t, indent + 4);
}

std::string EditTimeline::toYaml(const std::string& audioAs) const {
    if (!source.empty()) return patchSource(*this);
    std::ostringstream out;
    out << "# julia4d studio timeline: the base scene, then tracks of keys placed by frame\n";
    if (fpsNum > 0)
        out << (fpsDen == 1 ? fmt::format("fps: {}\n", fpsNum) : fmt::format("fps: {}/{}\n", fpsNum, fpsDen));
    else
        out << fmt::format("fps: {}\n", fps);
    out << fmt::format("frames: {}\n", frames);
    if (!audio.empty()) out << "audio: " << yamlPathText(audioAs.empty() ? audio : audioAs) << "\n";
    out << sceneToYaml(base);
    if (!tracks.empty()) out << "tracks:\n";
    for (const EditTrack& t : tracks) out << trackYaml(t, t.path, 2);
    return out.str();
}

std::vector<std::string> EditTimeline::setKeys(double frame,
                                               const std::vector<std::pair<std::string, std::string>>& values,
                                               Interp interp, const std::function<Scene(double)>& before) {
    if (!(frame >= 0) || frame > MAX_FRAME_NUMBER) throw InputError(STUDIO, "frame", fmt::format("{} is not a frame", frame));
    std::vector<std::string> skipped;
    // Parse every value first (the registry checks paths, widths and choices), then apply all.
    std::vector<EditTrack> staged;
    SceneDoc probe;
    probe.scene = base;
    for (size_t i = 0; i < values.size(); ++i) {
        auto target = resolveParam(values[i].first);
        if (!target) throw InputError(STUDIO, values[i].first, "unknown key");
        applyRequestLine(probe, values[i].first, values[i].second, int(i + 1));
        EditTrack t;
        t.path = target->path;
        t.isEnum = target->param->kind == ParamKind::Enum;
        EditKey k;
        k.frame = frame;
        k.interp = t.isEnum ? Interp::Step : interp;
        if (t.isEnum)
            k.choice = getEnum(probe.scene, *target->param);
        else if (target->param->kind == ParamKind::NumberOrAuto && isAuto(probe.scene, *target->param))
            throw InputError(STUDIO, t.path, "auto cannot be keyed; give a number");
        else
            k.value = getNumeric(probe.scene, *target);
        t.keys.push_back(std::move(k));
        staged.push_back(std::move(t));
    }
    // The frames keyed so far, and the scenes there before this edit (for pinning new tracks).
    const std::vector<double> keyed = keyFrames();
    std::vector<Scene> beforeScenes;
    if (before)
        for (double f : keyed) beforeScenes.push_back(before(f));
    for (EditTrack& s : staged) {
        auto it = std::find_if(tracks.begin(), tracks.end(), [&](const EditTrack& t) { return t.path == s.path; });
        if (it != tracks.end() && it->driven()) {
            skipped.push_back(s.path);
            continue;
        }
        if (it == tracks.end()) {
            // A new track holds its one value at every frame; pinned at the frames keyed so far,
            // those frames keep what they showed.
            s.edited = true;
            auto target = resolveParam(s.path);
            for (size_t i = 0; i < keyed.size() && before; ++i) {
                if (keyed[i] == frame) continue;
                EditKey pin = s.keys[0];
                pin.frame = keyed[i];
                if (s.isEnum)
                    pin.choice = getEnum(beforeScenes[i], *target->param);
                else
                    pin.value = getNumeric(beforeScenes[i], *target);
                s.keys.push_back(std::move(pin));
            }
            std::sort(s.keys.begin(), s.keys.end(), [](const EditKey& a, const EditKey& b) { return a.frame < b.frame; });
            tracks.push_back(std::move(s));
            continue;
        }
        it->edited = true;
        EditKey& k = s.keys[0];
        auto pos = std::lower_bound(it->keys.begin(), it->keys.end(), frame,
                                    [](const EditKey& a, double f) { return a.frame < f; });
        if (pos != it->keys.end() && pos->frame == frame)
            *pos = std::move(k);
        else
            it->keys.insert(pos, std::move(k));
    }
    return skipped;
}

bool EditTimeline::deleteKeys(double frame) {
    bool any = false;
    for (EditTrack& t : tracks) {
        auto n = t.keys.size();
        if (t.driven()) continue;
        std::erase_if(t.keys, [&](const EditKey& k) { return k.frame == frame; });
        t.edited |= t.keys.size() != n;
        any |= t.keys.size() != n;
    }
    std::erase_if(tracks, [](const EditTrack& t) { return t.keys.empty() && !t.driven(); });
    return any;
}

bool EditTimeline::moveKeys(double from, double to) {
    if (!(to >= 0) || to > MAX_FRAME_NUMBER) throw InputError(STUDIO, "frame", fmt::format("{} is not a frame", to));
    if (from == to) return true;
    bool any = false;
    for (const EditTrack& t : tracks) {
        if (t.driven()) continue;
        bool hasFrom = false, hasTo = false;
        for (const EditKey& k : t.keys) {
            hasFrom |= k.frame == from;
            hasTo |= k.frame == to;
        }
        if (hasFrom && hasTo)
            throw InputError(STUDIO, "tracks." + t.path, fmt::format("a key already sits at frame {}", to));
        any |= hasFrom;
    }
    for (EditTrack& t : tracks) {
        if (t.driven()) continue;
        for (EditKey& k : t.keys)
            if (k.frame == from) k.frame = to, t.edited = true;
        std::sort(t.keys.begin(), t.keys.end(), [](const EditKey& a, const EditKey& b) { return a.frame < b.frame; });
    }
    return any;
}

std::vector<double> EditTimeline::keyFrames() const {
    std::vector<double> f;
    for (const EditTrack& t : tracks)
        for (const EditKey& k : t.keys) f.push_back(k.frame);
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
    return f;
}

Timeline compileTimeline(const std::string& yaml, const std::string& name, const std::string& home) {
    const std::string path = home.empty() ? name : home;
    try {
        Timeline tl = loadTimelineText(yaml, path, decodeAudioMono);
        tl.validateAllFrames();
        tl.file = name;
        return tl;
    } catch (const InputError& e) {
        SourceLoc loc = e.loc();
        if (loc.file == path) loc.file = name;
        throw InputError(loc, e.key(), replaceAll(e.message(), path, name));
    }
}

}  // namespace j4d::studio
