#include "studio/track_edits.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/params.h"
#include "timeline/expr.h"
#include "timeline/timeline.h"

namespace j4d::studio {

namespace {

const SourceLoc STUDIO{"studio", 0, 0};

EditTrack& trackOf(EditTimeline& e, const std::string& path) {
    auto target = resolveParam(path);
    if (!target) throw InputError(STUDIO, path, "unknown key");
    auto it = std::find_if(e.tracks.begin(), e.tracks.end(), [&](const EditTrack& t) { return t.path == target->path; });
    if (it == e.tracks.end()) throw InputError(STUDIO, "tracks." + target->path, "no such track");
    return *it;
}

void checkWidth(const std::vector<double>& v, size_t width, const std::string& key) {
    if (v.size() != width)
        throw InputError(STUDIO, key, fmt::format("expected {} number{}, got {}", width, width == 1 ? "" : "s", v.size()));
    for (double x : v)
        if (!std::isfinite(x)) throw InputError(STUDIO, key, "expected finite numbers");
}

nlohmann::json finiteOrNull(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

void editKey(EditTimeline& e, const std::string& path, double frame, const KeyChange& c) {
    EditTrack& t = trackOf(e, path);
    const std::string key = "tracks." + t.path;
    auto k = std::find_if(t.keys.begin(), t.keys.end(), [&](const EditKey& x) { return x.frame == frame; });
    if (k == t.keys.end()) throw InputError(STUDIO, key, fmt::format("no key at frame {}", frame));
    if (c.remove) {
        if (c.frame || c.value || c.interp || c.in || c.out)
            throw InputError(STUDIO, key, "a deleted key cannot also be changed");
        t.keys.erase(k);
        t.edited = true;
        if (t.keys.empty() && t.add.empty()) e.tracks.erase(e.tracks.begin() + (&t - e.tracks.data()));
        return;
    }
    if (t.isEnum && (c.value || c.interp || c.in || c.out))
        throw InputError(STUDIO, key, "a choice's keys only step: only their frame can change");
    const size_t width = k->value.size();
    if (c.value) checkWidth(*c.value, width, key + ".value");
    for (const auto* h : {&c.in, &c.out})
        if (*h && !(*h)->empty()) checkWidth(**h, width, key + (h == &c.in ? ".in" : ".out"));
    if (c.frame) {
        if (!(*c.frame >= 0) || *c.frame > MAX_KEY_FRAME)
            throw InputError(STUDIO, key, fmt::format("{} is not a frame", *c.frame));
        if (*c.frame != frame && std::any_of(t.keys.begin(), t.keys.end(), [&](const EditKey& x) { return x.frame == *c.frame; }))
            throw InputError(STUDIO, key, fmt::format("a key already sits at frame {}", *c.frame));
    }
    if (c.value) k->value = *c.value;
    if (c.interp) k->interp = *c.interp;
    if (c.in) k->in = *c.in;
    if (c.out) k->out = *c.out;
    if (c.frame) k->frame = *c.frame;
    t.edited = true;  // written afresh on save
    std::sort(t.keys.begin(), t.keys.end(), [](const EditKey& a, const EditKey& b) { return a.frame < b.frame; });
}

void editAudio(EditTimeline& e, const std::string& path, const AudioChange& c) {
    EditTrack& t = trackOf(e, path);
    const std::string key = "tracks." + t.path + ".audio";
    if (!t.isAudio) throw InputError(STUDIO, "tracks." + t.path, "not an audio track");
    if (c.band) checkWidth(*c.band, 2, key + ".band");
    for (const auto* d : {&c.attack, &c.release})
        if (*d && !std::isfinite(**d)) throw InputError(STUDIO, key + (d == &c.attack ? ".attack" : ".release"), "expected seconds");
    if (c.lo) checkWidth(*c.lo, t.audioLo.size(), key + ".range");
    if (c.hi) checkWidth(*c.hi, t.audioHi.size(), key + ".range");
    if (c.band) t.band.lo = (*c.band)[0], t.band.hi = (*c.band)[1];
    if (c.attack) t.band.attack = *c.attack;
    if (c.release) t.band.release = *c.release;
    if (c.lo) t.audioLo = *c.lo;
    if (c.hi) t.audioHi = *c.hi;
    t.edited = true;  // written afresh on save
}

void setFormulas(EditTimeline& e, const std::string& path, const std::string& form,
                 const std::vector<std::string>& formulas) {
    auto target = resolveParam(path);
    if (!target) throw InputError(STUDIO, path, "unknown key");
    const std::string key = "tracks." + target->path + "." + form;
    if (form != "expr" && form != "add") throw InputError(STUDIO, "form", "expected expr or add");
    if (target->param->kind == ParamKind::Enum) throw InputError(STUDIO, key, "a choice can only be keyed");
    const size_t width = size_t(targetWidth(*target));
    if (!(form == "add" && formulas.empty()) && formulas.size() != width)
        throw InputError(STUDIO, key, fmt::format("expected {} formula{} (one per component), got {}", width,
                                                  width == 1 ? "" : "s", formulas.size()));
    // The loader's parser, so that what is accepted here loads; the column is the formula's own.
    for (size_t i = 0; i < formulas.size(); ++i) {
        if (formulas[i].size() > MAX_FORMULA_CHARS)
            throw FormulaError(int(i), int(MAX_FORMULA_CHARS) + 1,
                               fmt::format("a formula may hold at most {} characters", MAX_FORMULA_CHARS));
        try {
            Expr probe(formulas[i]);
        } catch (const ExprError& x) {
            throw FormulaError(int(i), x.offset() + 1, x.what());
        }
    }
    auto it = std::find_if(e.tracks.begin(), e.tracks.end(), [&](const EditTrack& t) { return t.path == target->path; });
    if (it == e.tracks.end()) {
        if (form == "add") throw InputError(STUDIO, key, "add rides on a track: key it or give it a formula first");
        EditTrack t;
        t.path = target->path;
        e.tracks.push_back(std::move(t));
        it = e.tracks.end() - 1;
    }
    it->edited = true;  // written afresh on save, through the writer
    if (form == "add") {
        it->add = formulas;
        return;
    }
    it->expr = formulas;
    it->keys.clear();
    it->isAudio = false;
}

bool removeTrack(EditTimeline& e, const std::string& path) {
    auto target = resolveParam(path);
    if (!target) throw InputError(STUDIO, path, "unknown key");
    auto n = e.tracks.size();
    std::erase_if(e.tracks, [&](const EditTrack& t) { return t.path == target->path; });
    return e.tracks.size() != n;
}

std::string registryJson() {
    const Scene defaults;
    auto out = nlohmann::json::array();
    for (const ParamInfo& p : sceneParams()) {
        nlohmann::json j;
        j["path"] = p.path;
        j["section"] = p.path.substr(0, p.path.find('.'));
        j["doc"] = p.doc;
        const bool isEnum = p.kind == ParamKind::Enum;
        switch (p.kind) {
            case ParamKind::Number: j["kind"] = "number"; break;
            case ParamKind::Integer: j["kind"] = "integer"; break;
            case ParamKind::Vector2: j["kind"] = "vector2"; break;
            case ParamKind::Vector3: j["kind"] = "vector3"; break;
            case ParamKind::Vector4: j["kind"] = "vector4"; break;
            case ParamKind::Enum: j["kind"] = "enum"; break;
            case ParamKind::NumberOrAuto: j["kind"] = "number_or_auto"; break;
        }
        j[isEnum ? "choices" : "components"] = std::vector<std::string>(p.choices.begin(), p.choices.end());
        if (isEnum)
            j["default"] = getEnum(defaults, p);
        else if (isAuto(defaults, p))
            j["default"] = "auto";
        else {
            auto v = getNumeric(defaults, ParamTarget{&p, -1, p.path});
            j["default"] = v.size() == 1 ? finiteOrNull(v[0]) : nlohmann::json(v);
        }
        if (const auto& r = p.range)
            j["range"] = {{"lo", finiteOrNull(r->lo)}, {"hi", finiteOrNull(r->hi)}, {"loOpen", r->loOpen},
                          {"hiOpen", r->hiOpen}};
        else
            j["range"] = nullptr;
        out.push_back(std::move(j));
    }
    return out.dump();
}

}  // namespace j4d::studio
