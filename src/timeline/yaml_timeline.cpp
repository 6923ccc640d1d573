#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "timeline/timeline.h"
#include "timeline/yaml_util.h"

namespace j4d {

namespace {

namespace fs = std::filesystem;
using detail::describe;
using detail::locOf;

const std::set<std::string> TIMELINE_KEYS = {"scene", "fps", "duration", "frames", "tracks"};

uint64_t fnv1a(const std::string& s, uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::string readFile(const std::string& path, const SourceLoc& from, const std::string& key) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(from, key, "cannot open \"" + path + "\"");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

Interp parseInterp(const YAML::Node& n, const std::string& file, const std::string& key) {
    static const std::vector<std::string> names = {"step", "linear", "smooth", "ease", "bezier"};
    std::string s = n.IsScalar() ? n.Scalar() : "";
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == s) return Interp(i);
    std::string guess = didYouMean(s, names);
    throw InputError(locOf(file, n), key,
                     "unknown interp " + describe(n) + ": use step, linear, smooth, ease or bezier" +
                         (guess.empty() ? "" : " (did you mean " + guess + "?)"));
}

Track parseTrack(const YAML::Node& keyNode, const YAML::Node& list, const std::string& file, double fps) {
    std::string path = keyNode.Scalar();
    auto target = resolveParam(path);
    if (!target) {
        std::string guess = didYouMean(path, allParamPaths());
        throw InputError(locOf(file, keyNode), "tracks." + path,
                         "unknown track key" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)"));
    }
    Track t;
    t.target = *target;
    t.loc = locOf(file, keyNode);
    const std::string key = "tracks." + path;
    if (!list.IsSequence() || list.size() == 0)
        throw InputError(locOf(file, list), key, "expected a list of keys, got " + describe(list));
    bool isEnum = target->param->kind == ParamKind::Enum;
    int width = targetWidth(*target);
    for (const auto& k : list) {
        Keyframe kf;
        kf.interp = isEnum ? Interp::Step : Interp::Smooth;
        bool hasTime = false, hasFrame = false, hasValue = false;
        for (auto& [name, v] : detail::mapEntries(k, file, key)) {
            std::string n = name.Scalar();
            if (n == "time") {
                kf.time = detail::number(v, file, key + ".time") * fps;
                hasTime = true;
            } else if (n == "frame") {
                kf.time = detail::number(v, file, key + ".frame");
                hasFrame = true;
            } else if (n == "value") {
                hasValue = true;
                if (isEnum) {
                    Scene probe;
                    detail::assignParam(probe, *target, v, file);  // checks the name
                    t.enumValues.push_back(v.Scalar());
                } else {
                    kf.value = detail::numbers(v, width, file, key + ".value");
                }
            } else if (n == "interp") {
                kf.interp = parseInterp(v, file, key + ".interp");
                if (isEnum && kf.interp != Interp::Step)
                    throw InputError(locOf(file, v), key + ".interp", "a choice can only step");
            } else if (n == "in" || n == "out") {
                (n == "in" ? kf.in : kf.out) = detail::numbers(v, width, file, key + "." + n);
            } else {
                std::string guess = didYouMean(n, {"time", "frame", "value", "interp", "in", "out"});
                throw InputError(
                    locOf(file, name), key + "." + n,
                    "unknown key field" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)"));
            }
        }
        if (hasTime == hasFrame)
            throw InputError(locOf(file, k), key, "each key needs exactly one of time (seconds) or frame");
        if (!hasValue) throw InputError(locOf(file, k), key, "key has no value");
        if (!t.keys.empty() && !(kf.time > t.keys.back().time))
            throw InputError(
                locOf(file, k), key,
                kf.time == t.keys.back().time ? "two keys at the same time" : "keys must be in increasing time order");
        t.keys.push_back(std::move(kf));
        t.keyLocs.push_back(locOf(file, k));
    }
    if (isEnum)
        for (auto& kf : t.keys) kf.value = {0};
    return t;
}

}  // namespace

bool looksLikeTimeline(const std::string& path) {
    const YAML::Node root = detail::parseYamlFile(path);
    if (!root.IsMap()) return false;
    for (const auto& k : TIMELINE_KEYS)
        if (root[k]) return true;
    return false;
}

Timeline loadTimeline(const std::string& path) {
    return loadTimelineText(readFile(path, {path, 0, 0}, ""), path);
}

Timeline loadTimelineText(const std::string& text, const std::string& path) {
    const YAML::Node root = detail::parseYaml(text, path);
    if (!root.IsMap()) throw InputError({path, 1, 1}, "", "a timeline is a map of keys");
    Timeline tl;
    tl.file = path;
    tl.hash = fnv1a(text);

    // Base scene first, then the timeline's own section overrides.
    if (YAML::Node sc = root["scene"]) {
        if (!sc.IsScalar()) throw InputError(locOf(path, sc), "scene", "expected a file name, got " + describe(sc));
        fs::path base = fs::path(path).parent_path() / sc.Scalar();
        std::string baseText = readFile(base.string(), locOf(path, sc), "scene");
        tl.hash = fnv1a(baseText, tl.hash);
        tl.base = loadSceneFile(base.string());
    } else {
        tl.base.file = path;
    }
    detail::applyMap(tl.base, root, path, "", TIMELINE_KEYS);

    tl.fps = 30;
    if (YAML::Node f = root["fps"]) {
        tl.fps = detail::number(f, path, "fps");
        if (tl.fps <= 0 || tl.fps > 1000) throw InputError(locOf(path, f), "fps", "must be in (0, 1000]");
    }
    YAML::Node dur = root["duration"], frames = root["frames"];
    if (dur && frames) throw InputError(locOf(path, frames), "frames", "give duration or frames, not both");
    if (frames) {
        double n = detail::number(frames, path, "frames");
        if (n != std::floor(n) || n < 1 || n > 1e7)
            throw InputError(locOf(path, frames), "frames", "expected a whole number of frames >= 1");
        tl.frameCount = int(n);
    } else if (dur) {
        double d = detail::number(dur, path, "duration");
        if (d <= 0 || d * tl.fps > 1e7) throw InputError(locOf(path, dur), "duration", "must be positive");
        tl.frameCount = std::max(1, int(std::lround(d * tl.fps)));
    } else {
        tl.frameCount = 1;
    }

    if (YAML::Node tracks = root["tracks"]) {
        std::vector<Track> whole, parts;
        for (auto& [k, v] : detail::mapEntries(tracks, path, "tracks")) {
            Track t = parseTrack(k, v, path, tl.fps);
            for (const auto& other : whole)
                if (other.target.path == t.target.path)
                    throw InputError(t.loc, "tracks." + k.Scalar(), "a second track for " + t.target.path);
            for (const auto& other : parts)
                if (other.target.path == t.target.path)
                    throw InputError(t.loc, "tracks." + k.Scalar(), "a second track for " + t.target.path);
            (t.target.component < 0 ? whole : parts).push_back(std::move(t));
        }
        tl.tracks = std::move(whole);
        for (auto& t : parts) tl.tracks.push_back(std::move(t));
    }
    // A key after the end time only bends the curve before it; say so, it is often a typo.
    for (const Track& t : tl.tracks)
        for (size_t i = 0; i < t.keys.size(); ++i)
            if (t.keys[i].time > tl.frameCount)
                tl.warnings.push_back(fmt::format(
                    "{}: warning: tracks.{}: key at frame {:g} is after the end (frame {}, "
                    "{:g} s); only its pull on the curve before it is seen",
                    t.keyLocs[i].str(), t.target.path, t.keys[i].time, tl.frameCount, tl.frameCount / tl.fps));
    tl.base.validate();
    return tl;
}

}  // namespace j4d
