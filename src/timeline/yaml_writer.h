#pragma once
// The one YAML writer: block-style YAML that the loaders (yaml_scene.cpp, yaml_timeline.cpp) read
// back, with numbers in shortest round-trip form so a written value reloads bit for bit. Scene
// files, `julia4d sample` and the studio's saved timelines are written through it.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/scene.h"

namespace j4d {

/// Writes maps by indentation (two spaces a level). Values are written as given: pass numbers
/// through yamlNumber/yamlList and names as they are (the callers write only plain scalars).
class YamlWriter {
  public:
    void comment(std::string_view text);                       // "# text"
    void entry(std::string_view key, std::string_view value);  // "key: value"
    void beginMap(std::string_view key);                       // "key:"; what follows is one level deeper
    void endMap();
    void item(std::string_view value);  // "- value": an item of the list under the open key
    const std::string& text() const { return m_out; }

  private:
    void indent();
    std::string m_out;
    int m_depth = 0;
};

/// Shortest text that reads back as exactly v ("0.1", "40", "1e+100").
std::string yamlNumber(double v);
/// A flow list of numbers: "[0, 0, 3, 0]".
std::string yamlList(const std::vector<double>& v);
/// A flow map of already-written values: "{frame: 0, value: 1, interp: linear}".
std::string yamlFlowMap(const std::vector<std::pair<std::string, std::string>>& entries);

/// Every scene key, grouped by section in the registry's order: YAML that loads back to the same
/// Scene bit for bit.
std::string sceneToYaml(const Scene& s);

}  // namespace j4d
