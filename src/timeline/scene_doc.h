#pragma once
// A Scene together with where each of its values came from, loaded from YAML and --set.

#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/scene.h"

namespace j4d {

struct SceneDoc {
    Scene scene;
    std::string file;                       // the file the scene came from ("" for defaults)
    std::map<std::string, SourceLoc> locs;  // key path -> where it was last set

    /// Where key (or, failing that, the whole file) was set.
    SourceLoc locOf(const std::string& key) const;
    /// validateScene() with this document's locations.
    void validate() const;
};

/// Loads a scene file (every key optional; unknown keys rejected). Throws InputError.
SceneDoc loadSceneFile(const std::string& path);
/// Loads a scene from YAML text; `name` is used in messages.
SceneDoc loadSceneText(const std::string& text, const std::string& name);

/// Applies "key.path=value" (value in YAML: 0.5, [0,0,3,0], quaternion, auto). Throws InputError
/// located at "--set N" (N = 1-based index of the option) with the column inside the value.
void applyOverride(SceneDoc& doc, const std::string& assignment, int index);

}  // namespace j4d
