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
    return 0;
}

}  // namespace j4d::cli
