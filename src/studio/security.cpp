#include "studio/security.h"

#include <fmt/format.h>
#include <random>
#include <regex>

namespace j4d::studio {

namespace fs = std::filesystem;

std::string makeToken() {
    std::random_device rd;  // /dev/urandom on Linux
    std::string t;
    for (int i = 0; i < 4; ++i) t += fmt::format("{:08x}", uint32_t(rd()));
    return t;
}

bool tokenMatches(const std::string& given, const std::string& token) {
    if (given.size() != token.size() || token.empty()) return false;
    unsigned diff = 0;
    for (size_t i = 0; i < token.size(); ++i) diff |= unsigned(given[i] ^ token[i]);
    return diff == 0;
}

static bool inside(const fs::path& root, const fs::path& p) {
    auto r = root.begin(), q = p.begin();
    for (; r != root.end(); ++r, ++q)
        if (q == p.end() || *r != *q) return false;
    return true;
}

fs::path resolveUnder(const fs::path& root, const std::string& relative) {
    if (relative.empty()) throw PathRefused("empty path");
    if (relative.find('\0') != std::string::npos) throw PathRefused("NUL in path");
    fs::path rel(relative);
    if (rel.is_absolute() || rel.has_root_name() || relative[0] == '/')
        throw PathRefused("\"" + relative + "\": absolute paths are refused; name a file inside the folder");
    for (const auto& part : rel)
        if (part == "..") throw PathRefused("\"" + relative + "\": \"..\" is refused");
    std::error_code ec;
    fs::path base = fs::canonical(root, ec);
    if (ec) throw PathRefused("the folder " + root.string() + " is gone");
    // weakly_canonical resolves every symlink along the part that exists, so a link that points
    // out of the folder (the file itself or a folder on the way) lands outside and is refused.
    fs::path full = fs::weakly_canonical(base / rel, ec);
    if (ec) throw PathRefused("\"" + relative + "\": " + ec.message());
    if (!inside(base, full) || full == base)
        throw PathRefused("\"" + relative + "\" leads outside the folder " + base.string());
    return full;
}

bool isInside(const fs::path& root, const fs::path& p) {
    std::error_code ec;
    fs::path base = fs::canonical(root, ec);
    if (ec) return false;
    fs::path full = fs::weakly_canonical(p, ec);
    return !ec && inside(base, full);
}

std::string baseSceneReference(const std::string& text) {
    static const std::regex line(R"re(^scene:[ \t]*(?:"([^"]*)"|'([^']*)'|([^#\r\n]*?))[ \t]*(?:#.*)?\r?$)re",
                                 std::regex::multiline);
    std::smatch m;
    if (!std::regex_search(text, m, line)) return "";
    for (int i = 1; i <= 3; ++i)
        if (m[i].matched) return m[i].str();
    return "";
}

bool isLoopback(const std::string& addr) {
    return addr == "localhost" || addr == "::1" || addr.rfind("127.", 0) == 0;
}

}  // namespace j4d::studio
