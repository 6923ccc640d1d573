#include "timeline/yaml_writer.h"

#include <fmt/format.h>

#include "core/check.h"
#include "scene/params.h"

namespace j4d {

void YamlWriter::indent() {
    m_out.append(size_t(2 * m_depth), ' ');
}

void YamlWriter::comment(std::string_view text) {
    indent();
    m_out += "# ";
    m_out += text;
    m_out += '\n';
}

void YamlWriter::entry(std::string_view key, std::string_view value) {
    indent();
    m_out += key;
    m_out += ": ";
    m_out += value;
    m_out += '\n';
}

void YamlWriter::beginMap(std::string_view key) {
    indent();
    m_out += key;
    m_out += ":\n";
    ++m_depth;
}

void YamlWriter::endMap() {
    J4D_CHECK(m_depth > 0);
    --m_depth;
}

void YamlWriter::item(std::string_view value) {
    indent();
    m_out += "- ";
    m_out += value;
    m_out += '\n';
}

std::string yamlNumber(double v) {
    return fmt::format("{}", v);
}

std::string yamlList(const std::vector<double>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + yamlNumber(v[i]);
    return s + "]";
}

std::string yamlFlowMap(const std::vector<std::pair<std::string, std::string>>& entries) {
    std::string s = "{";
    for (size_t i = 0; i < entries.size(); ++i) s += (i ? ", " : "") + entries[i].first + ": " + entries[i].second;
    return s + "}";
}

std::string sceneToYaml(const Scene& s) {
    // Key paths are section.name or section.group.name: a map per section and per group.
    YamlWriter out;
    std::string section, group;
    for (const auto& p : sceneParams()) {
        auto first = p.path.find('.');
        std::string sec = p.path.substr(0, first);
        std::string rest = p.path.substr(first + 1);
        std::string grp;
        if (auto d = rest.find('.'); d != std::string::npos) {
            grp = rest.substr(0, d);
            rest = rest.substr(d + 1);
        }
        if (sec != section || grp != group) {
            if (!group.empty()) out.endMap();
            if (sec != section) {
                if (!section.empty()) out.endMap();
                out.beginMap(sec);
                section = sec;
            }
            if (!grp.empty()) out.beginMap(grp);
            group = grp;
        }
        std::string value;
        if (p.kind == ParamKind::Enum)
            value = getEnum(s, p);
        else if (isAuto(s, p))
            value = "auto";
        else if (auto v = getNumeric(s, ParamTarget{&p, -1, p.path}); v.size() == 1)
            value = yamlNumber(v[0]);
        else
            value = yamlList(v);
        out.entry(rest, value);
    }
    return out.text();
}

}  // namespace j4d
