#pragma once
// yaml-cpp helpers shared by the scene and timeline loaders (the only yaml-cpp users).

#include <set>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "scene/params.h"

namespace j4d::detail {

inline SourceLoc locOf(const std::string& file, const YAML::Mark& m) {
    if (m.line < 0) return {file, 0, 0};
    return {file, m.line + 1, m.column + 1};
}
inline SourceLoc locOf(const std::string& file, const YAML::Node& n) {
    return locOf(file, n.Mark());
}

/// Parses a whole document, turning syntax errors into InputError.
YAML::Node parseYaml(const std::string& text, const std::string& file);
YAML::Node parseYamlFile(const std::string& path);

/// Longest excerpt of a scalar that a message quotes (escaped; a longer one ends in "...").
inline constexpr size_t MAX_QUOTE_CHARS = 40;

/// What a node holds, for messages: `"wide"` (escaped, at most MAX_QUOTE_CHARS), `a list of 3`, ...
std::string describe(const YAML::Node& n);
/// The node's shape without its content: `plain text`, `a list`, `a map`, `nothing`.
std::string describeShape(const YAML::Node& n);

/// One number; rejects non-numbers and non-finite values.
double number(const YAML::Node& n, const std::string& file, const std::string& key);
/// Exactly `width` numbers (width 1 accepts a bare number too).
std::vector<double> numbers(const YAML::Node& n, int width, const std::string& file, const std::string& key);

/// Assigns a YAML value to a scene parameter (or component), checking its type.
void assignParam(Scene& s, const ParamTarget& t, const YAML::Node& n, const std::string& file);

/// A short name of letters, digits, non-ASCII bytes, '_', '-' and '.': what a key can be, and safe to quote.
bool plausibleKeyName(const std::string& name);

/// Map keys in order, rejecting duplicates and non-scalar keys.
std::vector<std::pair<YAML::Node, YAML::Node>> mapEntries(const YAML::Node& map, const std::string& file,
                                                          const std::string& key);

}  // namespace j4d::detail

namespace j4d {
struct SceneDoc;
}
namespace j4d::detail {
/// Applies a YAML map whose keys are scene key paths below `prefix` ("" = the top level);
/// top-level names in `ignore` are left to the caller (the timeline's own keys).
void applyMap(SceneDoc& doc, const YAML::Node& map, const std::string& file, const std::string& prefix,
              const std::set<std::string>& ignore);
}  // namespace j4d::detail
