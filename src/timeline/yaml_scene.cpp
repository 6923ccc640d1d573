#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/input_file.h"
#include "scene/params.h"
#include "scene/validate.h"
#include "timeline/scene_doc.h"
#include "timeline/yaml_util.h"

namespace j4d {

namespace detail {

YAML::Node parseYaml(const std::string& text, const std::string& file) {
    try {
        return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        throw InputError(locOf(file, e.mark), "", "YAML syntax: " + e.msg);
    }
}

YAML::Node parseYamlFile(const std::string& path) {
    return parseYaml(readInputFile(path), path);
}

std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing";
    if (n.IsSequence()) return "a list of " + std::to_string(n.size());
    if (n.IsMap()) return "a map";
    return "\"" + escapeText(n.Scalar(), MAX_QUOTE_CHARS) + "\"";
}

std::string describeShape(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "plain text";
}

double number(const YAML::Node& n, const std::string& file, const std::string& key) {
    double v = 0;
    bool ok = n.IsScalar() && YAML::convert<double>::decode(n, v);
    // yaml-cpp also reads "1,5" style oddities as failures; reject booleans spelled as numbers too.
    if (!ok) throw InputError(locOf(file, n), key, "expected a number, got " + describe(n));
    if (!std::isfinite(v)) throw InputError(locOf(file, n), key, "expected a finite number, got " + describe(n));
    return v;
}

std::vector<double> numbers(const YAML::Node& n, int width, const std::string& file, const std::string& key) {
    if (width == 1 && n.IsScalar()) return {number(n, file, key)};
    if (!n.IsSequence() || int(n.size()) != width)
        throw InputError(locOf(file, n), key,
                         "expected a list of " + std::to_string(width) + " numbers, got " + describe(n));
    std::vector<double> v;
    for (const auto& e : n) v.push_back(number(e, file, key));
    return v;
}

void assignParam(Scene& s, const ParamTarget& t, const YAML::Node& n, const std::string& file) {
    const ParamInfo& p = *t.param;
    const std::string& key = t.path;
    switch (p.kind) {
        case ParamKind::Enum: {
            std::string name = n.IsScalar() ? n.Scalar() : "";
            if (!n.IsScalar() || !setEnum(s, p, name)) {
                std::string msg = "expected one of";
                for (const auto& c : p.choices) msg += " " + c;
                msg += ", got " + describe(n);
                std::string guess = didYouMean(name, p.choices);
                if (!guess.empty()) msg += " (did you mean " + guess + "?)";
                throw InputError(locOf(file, n), key, msg);
            }
            return;
        }
        case ParamKind::NumberOrAuto:
            if (n.IsScalar() && n.Scalar() == "auto") {
                setAuto(s, p);
                return;
            }
            break;
        case ParamKind::Integer: {
            double v = number(n, file, key);
            if (v != std::floor(v))
                throw InputError(locOf(file, n), key, "expected a whole number, got " + describe(n));
            if (std::abs(v) > 2e9)
                throw InputError(locOf(file, n), key, "is too large: " + describe(n) + " is beyond +-2000000000");
            break;
        }
        default:
            break;
    }
    setNumeric(s, t, numbers(n, targetWidth(t), file, key));
}

bool plausibleKeyName(const std::string& name) {
    if (name.empty() || name.size() > MAX_QUOTE_CHARS) return false;
    // Bytes >= 0x80 are allowed (a non-ASCII typo still gets its did-you-mean); InputError
    // escapes whatever is not valid UTF-8.
    for (char c : name) {
        auto u = static_cast<unsigned char>(c);
        if (!(std::isalnum(u) || u >= 0x80 || c == '_' || c == '.' || c == '-')) return false;
    }
    return true;
}

std::vector<std::pair<YAML::Node, YAML::Node>> mapEntries(const YAML::Node& map, const std::string& file,
                                                          const std::string& key) {
    if (!map.IsMap()) throw InputError(locOf(file, map), key, "expected a map of keys, got " + describe(map));
    std::vector<std::pair<YAML::Node, YAML::Node>> out;
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
        if (!it->first.IsScalar()) throw InputError(locOf(file, it->first), key, "keys must be plain names");
        std::string name = it->first.Scalar();
        if (!seen.insert(name).second)
            throw InputError(locOf(file, it->first), key.empty() ? name : key + "." + name, "duplicate key");
        out.emplace_back(it->first, it->second);
    }
    return out;
}

/// shading.preset sets every shading key, then the keys the document set explicitly (in this
/// file, its base scene or an earlier --set) are put back: explicit keys override the preset
/// wherever they stand.
void applyPreset(SceneDoc& doc, Preset preset) {
    Scene before = doc.scene;
    doc.scene.shading.applyPreset(preset);
    for (const auto& p : sceneParams()) {
        if (p.path.rfind("shading.", 0) != 0 || p.path == "shading.preset" || !doc.locs.count(p.path)) continue;
        ParamTarget whole{&p, -1, p.path};
        if (p.kind == ParamKind::Enum)
            setEnum(doc.scene, p, getEnum(before, p));
        else
            setNumeric(doc.scene, whole, getNumeric(before, whole));
    }
}

/// Applies a YAML map whose keys are scene key paths below `prefix` ("" = the top level).
void applyMap(SceneDoc& doc, const YAML::Node& map, const std::string& file, const std::string& prefix,
              const std::set<std::string>& ignore) {
    auto entries = mapEntries(map, file, prefix);
    // The preset first, whatever its place in the map, so the keys beside it override it.
    // (Indices, not a reordering: assigning a YAML::Node rebinds what it refers to.)
    std::vector<size_t> order;
    for (int pass = 0; pass < 2; ++pass)
        for (size_t i = 0; i < entries.size(); ++i)
            if ((prefix == "shading" && entries[i].first.Scalar() == "preset") == (pass == 0)) order.push_back(i);
    for (size_t idx : order) {
        const YAML::Node& k = entries[idx].first;
        const YAML::Node& v = entries[idx].second;
        std::string name = k.Scalar();
        if (name == "<<")
            throw InputError(locOf(file, k), prefix.empty() ? "<<" : prefix + ".<<",
                             "YAML merge keys are not supported: repeat the keys, or use an alias for a whole value");
        if (!plausibleKeyName(name))
            // Not even a key name (a line of some other file, say): do not quote it.
            throw InputError(locOf(file, k), prefix,
                             prefix.empty() ? "not a scene key: expected a name such as fractal or camera "
                                              "(is this a scene file?)"
                                            : "not a key name: expected letters, digits and _");
        if (prefix.empty() && ignore.count(name)) continue;
        std::string path = prefix.empty() ? name : prefix + "." + name;
        const ParamInfo* exact = nullptr;
        bool isGroup = false;
        for (const auto& p : sceneParams()) {
            if (p.path == path) exact = &p;
            if (p.path.rfind(path + ".", 0) == 0) isGroup = true;
        }
        if (exact) {
            assignParam(doc.scene, ParamTarget{exact, -1, path}, v, file);
            if (path == "shading.preset") applyPreset(doc, doc.scene.shading.preset);
            doc.locs[path] = locOf(file, v);
        } else if (isGroup && !v.IsMap() && path == "shading.background") {
            // One colour for the whole background: top and bottom alike.
            for (const char* end : {".top", ".bottom"}) {
                const ParamInfo* p = nullptr;
                for (const auto& q : sceneParams())
                    if (q.path == path + end) p = &q;
                assignParam(doc.scene, ParamTarget{p, -1, path + end}, v, file);
                doc.locs[path + end] = locOf(file, v);
            }
        } else if (isGroup) {
            doc.locs[path] = locOf(file, k);
            applyMap(doc, v, file, path, ignore);
        } else {
            // Suggest among the keys that can stand here.
            std::vector<std::string> siblings;
            for (const auto& p : sceneParams()) {
                if (!prefix.empty() && p.path.rfind(prefix + ".", 0) != 0) continue;
                std::string rest = prefix.empty() ? p.path : p.path.substr(prefix.size() + 1);
                siblings.push_back(rest.substr(0, rest.find('.')));
            }
            for (const auto& i : ignore) siblings.push_back(i);
            std::string guess = didYouMean(name, siblings);
            throw InputError(locOf(file, k), path,
                             "unknown key" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)"));
        }
    }
}

}  // namespace detail

SourceLoc SceneDoc::locOf(const std::string& key) const {
    for (std::string k = key;;) {
        if (auto it = locs.find(k); it != locs.end()) return it->second;
        auto dot = k.rfind('.');
        if (dot == std::string::npos) break;
        k = k.substr(0, dot);
    }
    return {file.empty() ? "<defaults>" : file, 0, 0};
}

void SceneDoc::validate() const {
    validateScene(scene, [this](const std::string& k) { return locOf(k); });
}

static SceneDoc fromNode(const YAML::Node& root, const std::string& name) {
    SceneDoc doc;
    doc.file = name;
    if (!root.IsDefined() || root.IsNull()) return doc;
    // Not a map at all: most likely not a scene file. Say so without quoting what it holds.
    if (!root.IsMap())
        throw InputError(detail::locOf(name, root), "",
                         "not a scene file: expected a YAML map of keys (fractal:, camera:, ...), got " +
                             detail::describeShape(root));
    detail::applyMap(doc, root, name, "", {});
    return doc;
}

SceneDoc loadSceneFile(const std::string& path) {
    SceneDoc doc = fromNode(detail::parseYamlFile(path), path);
    doc.validate();
    return doc;
}

SceneDoc loadSceneText(const std::string& text, const std::string& name) {
    SceneDoc doc = fromNode(detail::parseYaml(text, name), name);
    doc.validate();
    return doc;
}

void applyOverride(SceneDoc& doc, const std::string& assignment, int index) {
    std::string file = "--set " + std::to_string(index);
    auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError({file, 1, 1}, assignment, "expected key.path=value");
    std::string key = assignment.substr(0, eq);
    if (key == "shading.background") {
        // The scene file's forms: one colour (top and bottom alike) or {top: .., bottom: ..}.
        YAML::Node value = detail::parseYaml(assignment.substr(eq + 1), file);
        YAML::Mark m = value.Mark();
        SourceLoc loc{file, 1, (m.column >= 0 ? m.column : 0) + int(eq) + 2};
        for (const char* end : {"top", "bottom"}) {
            YAML::Node part = value.IsMap() ? value[end] : value;
            if (!part) continue;
            auto t = resolveParam(key + "." + end);
            try {
                detail::assignParam(doc.scene, *t, part, file);
            } catch (const InputError& e) {
                throw InputError(loc, e.key(), e.message());
            }
            doc.locs[t->path] = loc;
        }
        if (value.IsMap())
            for (auto it = value.begin(); it != value.end(); ++it)
                if (!it->first.IsScalar() || (it->first.Scalar() != "top" && it->first.Scalar() != "bottom"))
                    throw InputError(loc, key, "expected one colour or {top: [r, g, b], bottom: [r, g, b]}");
        return;
    }
    auto target = resolveParam(key);
    if (!target) {
        std::string guess = didYouMean(key, allParamPaths());
        throw InputError({file, 1, 1}, key,
                         "unknown key" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)"));
    }
    YAML::Node value = detail::parseYaml(assignment.substr(eq + 1), file);
    // Columns inside the value are shifted by "key=" so they point into the whole argument.
    YAML::Mark m = value.Mark();
    SourceLoc loc{file, 1, (m.column >= 0 ? m.column : 0) + int(eq) + 2};
    try {
        detail::assignParam(doc.scene, *target, value, file);
    } catch (const InputError& e) {
        throw InputError(loc, e.key(), e.message());
    }
    if (target->param->path == "shading.preset") detail::applyPreset(doc, doc.scene.shading.preset);
    doc.locs[target->param->path] = loc;
    doc.locs[target->path] = loc;
}

}  // namespace j4d
