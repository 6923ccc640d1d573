#include "studio/security.h"

#include <fmt/format.h>
#include <random>
#include <algorithm>
#include <set>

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

bool hasHiddenPart(const fs::path& p) {
    for (const auto& part : p) {
        const std::string s = part.string();
        if (s.size() > 1 && s[0] == '.' && s != "..") return true;
    }
    return false;
}

fs::path resolveServable(const fs::path& root, const std::string& relative) {
    fs::path full = resolveUnder(root, relative);
    if (hasHiddenPart(fs::path(relative)) || hasHiddenPart(fs::relative(full, fs::canonical(root))))
        throw PathRefused("\"" + relative + "\": hidden files and folders are not served");
    static const std::set<std::string> kinds = {".mp4", ".webm", ".mkv", ".mov", ".png", ".jpg", ".jpeg",
                                                ".wav", ".mp3", ".flac", ".ogg", ".opus", ".m4a"};
    std::string ext = full.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (!kinds.count(ext))
        throw PathRefused("\"" + relative + "\": the studio serves videos, images and sound only");
    return full;
}

void checkReference(const fs::path& root, const std::string& path, const SourceLoc& at, const std::string& key) {
    std::error_code ec;
    fs::path base = fs::canonical(root, ec);
    // Lexically first (no file is touched for a path that leaves the folder by its name), then
    // with the links resolved; either way the same words.
    fs::path lexical = fs::path(path).lexically_normal();
    bool ok = !ec && inside(base, lexical) && isInside(base, lexical);
    if (ok) {
        fs::path full = fs::weakly_canonical(lexical, ec);
        ok = !ec && !hasHiddenPart(fs::relative(full, base, ec)) && !ec;
    }
    if (!ok)
        throw PathRefused(fmt::format("{}: {}: refused: the studio opens only files inside its folder (and no hidden ones)",
                                      at.str(), key));
}

bool isLoopback(const std::string& addr) {
    return addr == "localhost" || addr == "::1" || addr.rfind("127.", 0) == 0;
}

}  // namespace j4d::studio
