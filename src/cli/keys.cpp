// julia4d keys: the README's key table, from the key registry.

#include <fmt/format.h>
#include <iostream>

#include "cli/commands.h"
#include "scene/params.h"

namespace j4d::cli {

int keysCommand() {
    // A Markdown table, so the README's can be regenerated: julia4d keys > table.md
    Scene defaults;
    std::cout << "| key | default | meaning |\n|---|---|---|\n";
    for (const auto& p : sceneParams()) {
        std::string value;
        if (p.kind == ParamKind::Enum)
            value = getEnum(defaults, p);
        else if (isAuto(defaults, p))
            value = "auto";
        else {
            auto v = getNumeric(defaults, ParamTarget{&p, -1, p.path});
            for (size_t i = 0; i < v.size(); ++i) value += (i ? ", " : "") + fmt::format("{}", v[i]);
            if (v.size() > 1) value = "[" + value + "]";
        }
        std::string doc = p.doc;
        if (p.kind == ParamKind::Enum) {
            doc += ":";
            for (const auto& c : p.choices) doc += " `" + c + "`";
        }
        std::cout << fmt::format("| `{}` | `{}` | {} |\n", p.path, value, doc);
    }
    // The forms a timeline track takes (timeline/yaml_forms.h).
    std::cout << "\n| track form | example | meaning |\n|---|---|---|\n"
                 "| keys | `fov: [{time: 0, value: 40}, {time: 2, value: 60}]` | keyframes, interpolated "
                 "(also `{keys: [...]}`) |\n"
                 "| `expr` | `camera.rotate.xw: {expr: \"20*sin(2*pi*t/8)\"}` | a formula of t (seconds), f "
                 "(frame), T (duration), fps; a vector key takes a list, one per component |\n"
                 "| `audio` | `fractal.mu.j: {audio: {band: [50, 200], attack: 0.05, release: 0.3, range: [0, "
                 "0.3]}}` | the soundtrack's level in a band (Hz), smoothed (attack/release: seconds to go "
                 "90% of the way; defaults 0.01, 0.2), normalised over the song, mapped to range "
                 "(default [0, 1]) |\n"
                 "| `add` | `mu.i: {keys: [...], add: \"0.02*sin(2*pi*t)\"}` | a formula added to any of the "
                 "above |\n";
    return 0;
}

}  // namespace j4d::cli
