#include "timeline/yaml_forms.h"

#include <fmt/format.h>

#include "timeline/yaml_util.h"

namespace j4d::detail {

namespace {

/// Characters of source text that spell the first `offset` characters of a quoted scalar.
int rawOffset(const std::string& raw, int offset) {
    if (raw.empty() || (raw[0] != '"' && raw[0] != '\'')) return offset;
    const char q = raw[0];
    size_t i = 1;
    for (int d = 0; d < offset && i < raw.size(); ++d) {
        if (q == '\'' && raw[i] == '\'' && i + 1 < raw.size() && raw[i + 1] == '\'') {
            i += 2;
        } else if (q == '"' && raw[i] == '\\' && i + 1 < raw.size()) {
            char c = raw[i + 1];
            i += c == 'x' ? 4 : c == 'u' ? 6 : c == 'U' ? 10 : 2;
        } else {
            ++i;
        }
    }
    return int(i);
}

std::shared_ptr<const Expr> parseExpr(const YAML::Node& n, const TrackFormContext& ctx, const std::string& key) {
    if (!n.IsScalar())
        throw InputError(locOf(ctx.file, n), key,
                         "expected a formula such as \"20*sin(2*pi*t/8)\", got " + describe(n));
    if (n.Scalar().size() > MAX_FORMULA_CHARS)
        throw InputError(locOf(ctx.file, n), key,
                         fmt::format("a formula may hold at most {} characters, this one has {}", MAX_FORMULA_CHARS,
                                     n.Scalar().size()));
    try {
        return std::make_shared<const Expr>(n.Scalar());
    } catch (const ExprError& e) {
        throw InputError(scalarCharLoc(ctx.file, ctx.text, n, e.offset()), key, e.what());
    }
}

void parseFormulas(const YAML::Node& n, int width, const TrackFormContext& ctx, const std::string& key,
                   std::vector<std::shared_ptr<const Expr>>& out, std::vector<SourceLoc>& locs) {
    if (width == 1) {
        out.push_back(parseExpr(n, ctx, key));
        locs.push_back(locOf(ctx.file, n));
        return;
    }
    if (!n.IsSequence() || int(n.size()) != width)
        throw InputError(locOf(ctx.file, n), key,
                         fmt::format("expected a list of {} formulas (one per component), got {}", width, describe(n)));
    for (const auto& e : n) {
        out.push_back(parseExpr(e, ctx, key));
        locs.push_back(locOf(ctx.file, e));
    }
}

void parseAudio(Track& t, const YAML::Node& n, const TrackFormContext& ctx, const std::string& key, int width) {
    if (ctx.audioRate <= 0)
        throw InputError(locOf(ctx.file, n), key,
                         "an audio track needs a soundtrack: add `audio: FILE` to the timeline");
    t.isAudio = true;
    bool hasBand = false;
    t.audioLo.assign(size_t(width), 0.0);
    t.audioHi.assign(size_t(width), 1.0);
    for (auto& [name, v] : mapEntries(n, ctx.file, key)) {
        std::string f = name.Scalar();
        const std::string fk = key + "." + f;
        if (f == "band") {
            std::vector<double> b = numbers(v, 2, ctx.file, fk);
            double nyquist = ctx.audioRate / 2.0;
            if (!(b[0] >= 0 && b[0] < b[1]))
                throw InputError(locOf(ctx.file, v), fk, "expected [low, high] in Hz with 0 <= low < high");
            if (b[0] >= nyquist)
                throw InputError(locOf(ctx.file, v), fk,
                                 fmt::format("the soundtrack holds frequencies up to {:g} Hz only", nyquist));
            t.band.lo = b[0];
            t.band.hi = std::min(b[1], nyquist);
            hasBand = true;
        } else if (f == "attack" || f == "release") {
            double s = number(v, ctx.file, fk);
            if (s < 0 || s > 60) throw InputError(locOf(ctx.file, v), fk, "expected seconds in [0, 60]");
            (f == "attack" ? t.band.attack : t.band.release) = s;
        } else if (f == "range") {
            if (!v.IsSequence() || v.size() != 2)
                throw InputError(locOf(ctx.file, v), fk, "expected [low, high], got " + describe(v));
            for (int end = 0; end < 2; ++end) {
                const YAML::Node& e = v[size_t(end)];
                std::vector<double> x = e.IsScalar() ? std::vector<double>(size_t(width), number(e, ctx.file, fk))
                                                     : numbers(e, width, ctx.file, fk);
                (end == 0 ? t.audioLo : t.audioHi) = x;
            }
        } else {
            std::string guess = didYouMean(f, {"band", "attack", "release", "range"});
            throw InputError(
                locOf(ctx.file, name), fk,
                "unknown audio field" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)"));
        }
    }
    if (!hasBand) throw InputError(locOf(ctx.file, n), key, "an audio track needs band: [low, high] in Hz");
}

}  // namespace

SourceLoc scalarCharLoc(const std::string& file, const std::string* text, const YAML::Node& n, int offset) {
    SourceLoc loc = locOf(file, n);
    const YAML::Mark m = n.Mark();
    if (loc.line == 0) return loc;
    std::string raw;
    if (text && m.pos >= 0 && size_t(m.pos) < text->size()) {
        size_t end = text->find('\n', size_t(m.pos));
        raw = text->substr(size_t(m.pos), end == std::string::npos ? std::string::npos : end - size_t(m.pos));
    }
    loc.column += rawOffset(raw, offset);
    return loc;
}

YAML::Node parseTrackForm(Track& t, const YAML::Node& map, const TrackFormContext& ctx) {
    const std::string key = "tracks." + t.target.path;
    if (t.target.param->kind == ParamKind::Enum)
        throw InputError(locOf(ctx.file, map), key, "a choice can only be keyed: give a list of keys");
    const int width = targetWidth(t.target);
    YAML::Node keys;
    int forms = 0;
    for (auto& [name, v] : mapEntries(map, ctx.file, key)) {
        std::string f = name.Scalar();
        if (f == "keys") {
            keys = v;
            ++forms;
        } else if (f == "expr") {
            parseFormulas(v, width, ctx, key + ".expr", t.expr, t.exprLocs);
            ++forms;
        } else if (f == "audio") {
            parseAudio(t, v, ctx, key + ".audio", width);
            ++forms;
        } else if (f == "add") {
            parseFormulas(v, width, ctx, key + ".add", t.add, t.addLocs);
        } else {
            std::string guess = didYouMean(f, {"keys", "expr", "audio", "add"});
            throw InputError(
                locOf(ctx.file, name), key + "." + f,
                "unknown track field" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)"));
        }
    }
    if (forms != 1)
        throw InputError(locOf(ctx.file, map), key,
                         "a track needs exactly one of keys, expr or audio (add may join any)");
    return keys;
}

}  // namespace j4d::detail
