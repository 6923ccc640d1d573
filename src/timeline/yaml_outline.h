#pragma once
// Where the entries of a YAML document lie in its text, for edits that keep the rest of the
// text byte for byte (the studio's saves, studio/source_patch.h): yaml-cpp drops comments when
// it writes, so such edits are made on the text, at the line and column it gives each node.

#include <string>
#include <vector>

namespace j4d {

/// A node's position: 0-based line and column, as yaml-cpp gives them.
struct YamlMark {
    int line = 0, column = 0;
};

/// One entry of a mapping: its key, where key and value start, and what the value is.
struct YamlEntry {
    std::string key;  // the key's text ("" when the key is not a scalar)
    bool keyIsScalar = false;
    YamlMark keyAt, valueAt;
    bool isNull = false, isScalar = false, isMap = false;
    bool isBlock = false;        // a map written in block style (not `{...}`)
    std::string scalar;          // the value, when it is a scalar
    std::vector<YamlEntry> entries;  // a map's own entries (their values' entries are not read)
};

/// The top-level entries of `text` in order (none when it is not a mapping), and one level of
/// the entries of each map among them. Throws RuntimeError for text that is not YAML.
std::vector<YamlEntry> yamlOutline(const std::string& text);

}  // namespace j4d
