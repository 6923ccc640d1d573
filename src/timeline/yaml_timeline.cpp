#include <algorithm>
#include <cmath>
#include <numeric>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <tuple>

#include "core/input_file.h"
#include "core/interrupt.h"
#include "timeline/timeline.h"
#include "timeline/yaml_forms.h"
#include "timeline/yaml_util.h"

namespace j4d {

namespace {

namespace fs = std::filesystem;
using detail::describe;
using detail::locOf;

const std::set<std::string> TIMELINE_KEYS = {"scene", "fps", "duration", "frames", "tracks", "audio"};

uint64_t fnv1a(std::string_view s, uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

/// fps: a positive number (30, 29.97) or an exact ratio (24000/1001, also as a string).
/// Returns the reduced ratio; decimals are taken exactly as written.
std::pair<int, int> parseFps(const YAML::Node& n, const std::string& file) {
    auto fail = [&](const std::string& why) { throw InputError(locOf(file, n), "fps", why); };
    const std::string expect = "expected a number or a ratio such as 30000/1001, got ";
    if (!n.IsScalar()) fail(expect + describe(n));
    const std::string text = n.Scalar();
    auto digits = [](const std::string& s) {
        return !s.empty() && s.size() <= 10 &&
               std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    int64_t num = 0, den = 1;
    if (auto slash = text.find('/'); slash != std::string::npos) {
        std::string a = text.substr(0, slash), b = text.substr(slash + 1);
        auto trim = [](std::string& s) {
            s.erase(0, s.find_first_not_of(' '));
            s.erase(s.find_last_not_of(' ') + 1);
        };
        trim(a);
        trim(b);
        if (!digits(a) || !digits(b)) fail(expect + describe(n));
        num = std::stoll(a);
        den = std::stoll(b);
        if (den == 0) fail("the ratio's denominator must not be 0");
    } else {
        double v = 0;
        if (!YAML::convert<double>::decode(n, v)) fail(expect + describe(n));
        if (!std::isfinite(v)) fail("expected a finite number, got " + describe(n));
        if (!(v > 0 && v <= MAX_FPS)) fail(fmt::format("must be in (0, {}]", MAX_FPS));
        auto dot = text.find('.');
        std::string ip = text.substr(0, dot), fp = dot == std::string::npos ? "" : text.substr(dot + 1);
        if (!ip.empty() && ip[0] == '+') ip.erase(0, 1);
        if (digits(ip.empty() ? "0" : ip) && (fp.empty() || (digits(fp) && fp.size() <= 6))) {
            // As written: 29.97 is 2997/100.
            den = 1;
            for (size_t i = 0; i < fp.size(); ++i) den *= 10;
            num = std::stoll(ip.empty() ? "0" : ip) * den + (fp.empty() ? 0 : std::stoll(fp));
        } else if (v == std::floor(v)) {
            num = int64_t(v);  // 3e1
        } else {
            // Other spellings (2.4e1, many decimals): the closest ratio with a denominator up to 1e6.
            int64_t h0 = 0, h1 = 1, k0 = 1, k1 = 0;
            double x = v;
            for (int i = 0; i < 64; ++i) {
                double a = std::floor(x);
                int64_t h2 = int64_t(a) * h1 + h0, k2 = int64_t(a) * k1 + k0;
                if (k2 > 1000000) break;
                h0 = h1, h1 = h2, k0 = k1, k1 = k2;
                if (x - a < 1e-12) break;
                x = 1 / (x - a);
            }
            num = h1;
            den = k1;
        }
    }
    int64_t g = std::gcd(num, den);
    if (g > 0) num /= g, den /= g;
    if (num <= 0 || double(num) > MAX_FPS * double(den)) fail(fmt::format("must be in (0, {}]", MAX_FPS));
    if (num > 1000000000 || den > 1000000000) fail("the ratio's terms must be at most 1000000000");
    return {int(num), int(den)};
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

Track parseTrack(const YAML::Node& keyNode, const YAML::Node& value, const std::string& file, double fps,
                 const detail::TrackFormContext& forms) {
    std::string path = keyNode.Scalar();
    if (!detail::plausibleKeyName(path))
        throw InputError(locOf(file, keyNode), "tracks", "not a key name: expected a scene key such as camera.fov");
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
    if (target->param->path == "shading.preset")
        throw InputError(t.loc, key,
                         "a preset is applied when the file is read and cannot be animated; animate its keys instead");
    YAML::Node list = value;
    if (value.IsMap()) {  // {expr: ...}, {audio: ...} or {keys: [...], add: ...}
        list = detail::parseTrackForm(t, value, forms);
        if (!t.expr.empty() || t.isAudio) return t;
    }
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
            }
            if (n == "time" || n == "frame") {
                if (!(std::abs(kf.time) <= MAX_KEY_FRAME))
                    throw InputError(locOf(file, v), key + "." + n,
                                     fmt::format("is more than {} frames away from frame 0", MAX_KEY_FRAME));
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
            } else if (!detail::plausibleKeyName(n)) {
                throw InputError(locOf(file, name), key,
                                 "not a key name: expected time, frame, value, interp, in or out");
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

Timeline loadTimeline(const std::string& path, const AudioDecoder& decodeAudio, const FileReferenceCheck& check) {
    return loadTimelineText(readInputFile(path), path, decodeAudio, check);
}

Timeline loadTimelineText(const std::string& text, const std::string& path, const AudioDecoder& decodeAudio,
                          const FileReferenceCheck& check) {
    const YAML::Node root = detail::parseYaml(text, path);
    if (!root.IsMap())
        throw InputError(
            {path, 1, 1}, "",
            "not a timeline: expected a YAML map of keys (fps:, tracks:, ...), got " + detail::describeShape(root));
    Timeline tl;
    tl.file = path;
    tl.hash = fnv1a(text);

    // Base scene first, then the timeline's own section overrides.
    if (YAML::Node sc = root["scene"]) {
        if (!sc.IsScalar()) throw InputError(locOf(path, sc), "scene", "expected a file name, got " + describe(sc));
        fs::path base = fs::path(path).parent_path() / sc.Scalar();
        if (sc.Scalar().empty()) throw InputError(locOf(path, sc), "scene", "expected a file name, got nothing");
        if (check) check(base.string(), locOf(path, sc), "scene");
        std::string baseText = readInputFile(base.string(), locOf(path, sc), "scene");
        tl.hash = fnv1a(baseText, tl.hash);
        tl.base = loadSceneText(baseText, base.string());  // the text just hashed, read once
    } else {
        tl.base.file = path;
    }
    detail::applyMap(tl.base, root, path, "", TIMELINE_KEYS);

    tl.fps = 30;
    if (YAML::Node f = root["fps"]) {
        auto [num, den] = parseFps(f, path);
        tl.fpsNum = num;
        tl.fpsDen = den;
        tl.fps = double(num) / double(den);
    }
    // The soundtrack: decoded once here; audio tracks are envelopes of it.
    AudioClip clip;
    if (YAML::Node a = root["audio"]) {
        if (!a.IsScalar() || a.Scalar().empty())
            throw InputError(locOf(path, a), "audio", "expected a sound file name, got " + describe(a));
        fs::path file = fs::path(path).parent_path() / a.Scalar();
        tl.audioFile = file.string();
        tl.audioLoc = locOf(path, a);
        if (check) check(tl.audioFile, tl.audioLoc, "audio");
        {  // checked as every input is (a regular file, never waited on), then hashed in pieces
            InputFile in(tl.audioFile, tl.audioLoc, "audio", "a sound file", MAX_AUDIO_BYTES);
            std::string piece(1 << 16, '\0');
            for (size_t n; (n = in.read(piece.data(), piece.size())) > 0;)
                tl.hash = fnv1a(std::string_view(piece).substr(0, n), tl.hash);
        }
        try {
            if (!decodeAudio) throw RuntimeError("no audio decoder is installed to read " + tl.audioFile);
            clip = decodeAudio(tl.audioFile);
        } catch (const RuntimeError& e) {
            throw InputError(tl.audioLoc, "audio", std::string("cannot decode \"") + tl.audioFile + "\": " + e.what());
        }
        if (clip.samples.empty()) throw InputError(tl.audioLoc, "audio", "\"" + tl.audioFile + "\" holds no sound");
        tl.audioDuration = clip.duration();
    }
    YAML::Node dur = root["duration"], frames = root["frames"];
    if (dur && frames) throw InputError(locOf(path, frames), "frames", "give duration or frames, not both");
    if (frames) {
        double n = detail::number(frames, path, "frames");
        if (n != std::floor(n) || n < 1)
            throw InputError(locOf(path, frames), "frames", "expected a whole number of frames >= 1");
        if (n > MAX_FRAMES)
            throw InputError(locOf(path, frames), "frames",
                             fmt::format("{} frames is more than the limit of {}", n, MAX_FRAMES));
        tl.frameCount = int(n);
    } else if (dur) {
        bool fromAudio = dur.IsScalar() && dur.Scalar() == "audio";
        if (fromAudio && tl.audioFile.empty())
            throw InputError(locOf(path, dur), "duration", "duration: audio needs a soundtrack (`audio: FILE`)");
        double d = fromAudio ? tl.audioDuration : detail::number(dur, path, "duration");
        if (d <= 0) throw InputError(locOf(path, dur), "duration", "must be positive");
        // The count is rounded first and the limit applies to it: 1000.0005 s at 1000 fps rounds
        // to 1,000,001 frames, one over.
        const double n = std::max(1.0, std::round(d * tl.fps));
        if (!(n <= MAX_FRAMES))
            throw InputError(locOf(path, dur), "duration",
                             fmt::format("{} s at {} fps is {:.0f} frames, more than the limit of {}", d, tl.fps, n,
                                         MAX_FRAMES));
        tl.frameCount = int(n);
    } else {
        tl.frameCount = 1;
    }

    if (YAML::Node tracks = root["tracks"]) {
        std::vector<Track> whole, parts;
        detail::TrackFormContext forms{path, &text, clip.rate};
        for (auto& [k, v] : detail::mapEntries(tracks, path, "tracks")) {
            checkInterrupt();
            Track t = parseTrack(k, v, path, tl.fps, forms);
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
    // The formulas' work per frame, capped as a whole (timeline.h): reported at the formula
    // that goes over, in the file's order.
    struct Formula {
        SourceLoc loc;
        std::string key;
        size_t chars;
    };
    std::vector<Formula> formulas;
    for (const Track& t : tl.tracks)
        for (int form = 0; form < 2; ++form) {
            const auto& list = form ? t.add : t.expr;
            const auto& locs = form ? t.addLocs : t.exprLocs;
            for (size_t i = 0; i < list.size(); ++i)
                formulas.push_back({i < locs.size() ? locs[i] : t.loc, "tracks." + t.target.path, list[i]->text().size()});
        }
    std::stable_sort(formulas.begin(), formulas.end(), [](const Formula& a, const Formula& b) {
        return std::tie(a.loc.line, a.loc.column) < std::tie(b.loc.line, b.loc.column);
    });
    size_t formulaChars = 0;
    for (const Formula& f : formulas) {
        formulaChars += f.chars;
        if (formulaChars > MAX_TIMELINE_FORMULA_CHARS)
            throw InputError(f.loc, f.key,
                             fmt::format("the timeline's formulas hold more than {} characters together (the cap on "
                                         "formula work per frame)",
                                         MAX_TIMELINE_FORMULA_CHARS));
    }
    std::vector<AudioBand> bands;
    for (const Track& t : tl.tracks)
        if (t.isAudio) bands.push_back(t.band);
    if (!bands.empty()) {
        auto env = bandEnvelopes(clip, tl.fps, tl.frameCount, bands);
        size_t i = 0;
        for (Track& t : tl.tracks)
            if (t.isAudio) t.envelope = std::move(env[i++]);
    }
    // A key after the end time only bends the curve before it; say so, it is often a typo.
    // One warning per track (the first such key), so a long track cannot flood the output.
    for (const Track& t : tl.tracks)
        for (size_t i = 0; i < t.keys.size(); ++i)
            if (t.keys[i].time > tl.frameCount) {
                size_t more = t.keys.size() - i - 1;
                tl.warnings.push_back(fmt::format(
                    "{}: warning: tracks.{}: key at frame {:g} is after the end (frame {}, "
                    "{:g} s); only its pull on the curve before it is seen{}",
                    t.keyLocs[i].str(), t.target.path, t.keys[i].time, tl.frameCount, tl.frameCount / tl.fps,
                    more ? fmt::format(" (and {} more key{} after it)", more, more > 1 ? "s" : "") : ""));
                break;
            }
    tl.base.validate();
    return tl;
}

}  // namespace j4d
