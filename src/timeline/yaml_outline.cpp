#include "timeline/yaml_outline.h"

#include <yaml-cpp/yaml.h>

#include "core/error.h"

namespace j4d {

namespace {

std::vector<YamlEntry> entriesOf(const YAML::Node& map, int depth) {
    std::vector<YamlEntry> out;
    if (!map.IsMap()) return out;
    for (auto it = map.begin(); it != map.end(); ++it) {
        // Copies: yaml-cpp's iterator hands out a temporary pair, so a reference into it dangles.
        const YAML::Node k = it->first, v = it->second;
        YamlEntry e;
        e.keyIsScalar = k.IsScalar();
        if (e.keyIsScalar) e.key = k.Scalar();
        e.keyAt = {k.Mark().line, k.Mark().column};
        e.valueAt = {v.Mark().line, v.Mark().column};
        e.isNull = v.IsNull();
        e.isScalar = v.IsScalar();
        e.isMap = v.IsMap();
        if (e.isScalar) e.scalar = v.Scalar();
        if (e.isMap) {
            e.isBlock = v.Style() == YAML::EmitterStyle::Block;
            if (depth > 1) e.entries = entriesOf(v, depth - 1);
        }
        out.push_back(std::move(e));
    }
    return out;
}

}  // namespace

std::vector<YamlEntry> yamlOutline(const std::string& text) {
    try {
        return entriesOf(YAML::Load(text), 2);
    } catch (const YAML::Exception& e) {
        throw RuntimeError(std::string("not YAML: ") + e.what());
    }
}

}  // namespace j4d
