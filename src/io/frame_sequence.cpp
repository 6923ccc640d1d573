#include "io/frame_sequence.h"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>

#include "core/error.h"
#include "core/interrupt.h"

namespace j4d {

namespace fs = std::filesystem;

namespace {

/// Finds the conversions "%[0| ][digits]d" in s; `count` of them, the first at [begin, end).
struct Conversion {
    int count = 0;
    size_t begin = 0, end = 0;
    std::string flags, digits;
};

Conversion findConversions(const std::string& s) {
    Conversion c;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] != '%') continue;
        size_t j = i + 1;
        std::string flags;
        if (j < s.size() && s[j] == '0') flags = s[j++];
        size_t d = j;
        while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
        if (j < s.size() && s[j] == 'd') {
            if (c.count++ == 0) {
                c.begin = i;
                c.end = j + 1;
                c.flags = flags;
                c.digits = s.substr(d, j - d);
            }
            i = j;
        }
    }
    return c;
}

}  // namespace

bool isFramePattern(const std::string& pattern) {
    return findConversions(pattern).count == 1;
}

FramePattern FramePattern::parse(const std::string& pattern) {
    Conversion c = findConversions(pattern);
    if (c.count == 0)
        throw RuntimeError("\"" + pattern + "\" has no frame number (write it like frames/frame_%05d.png)");
    if (c.count > 1) throw RuntimeError("\"" + pattern + "\" has more than one frame number conversion");
    FramePattern p;
    p.prefix = pattern.substr(0, c.begin);
    p.suffix = pattern.substr(c.end);
    // At most 9 digits are worth reading: anything longer is past the cap anyway.
    if (c.digits.size() > 2 || (!c.digits.empty() && std::stoi(c.digits) > MAX_FRAME_PAD))
        throw RuntimeError(
            fmt::format("\"{}\": the frame number's padding is at most {} digits", pattern, MAX_FRAME_PAD));
    p.width = c.digits.empty() ? 0 : std::stoi(c.digits);
    p.fill = c.flags == "0" ? '0' : ' ';
    return p;
}

std::string FramePattern::path(int index) const {
    if (index < 0 || index > MAX_FRAME_NUMBER)
        throw RuntimeError(fmt::format("frame number {} is outside 0-{}", index, MAX_FRAME_NUMBER));
    std::string num = std::to_string(index);
    if (num.size() < size_t(width)) num = std::string(size_t(width) - num.size(), fill) + num;
    return prefix + num + suffix;
}

int FramePattern::match(const std::string& name) const {
    std::string pre = fs::path(prefix).filename().string();
    if (!prefix.empty() && (prefix.back() == '/')) pre.clear();
    if (name.size() <= pre.size() + suffix.size()) return -1;
    if (name.compare(0, pre.size(), pre) != 0) return -1;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return -1;
    std::string num = name.substr(pre.size(), name.size() - pre.size() - suffix.size());
    size_t digits = num.size();
    if (digits == 0 || digits > 10) return -1;
    std::string trimmed = num;
    if (fill == ' ') trimmed.erase(0, trimmed.find_first_not_of(' '));
    if (trimmed.empty() || !std::all_of(trimmed.begin(), trimmed.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
        return -1;
    long long v = std::stoll(trimmed);
    if (v > MAX_FRAME_NUMBER) return -2;  // a frame name, but over the cap
    // The number must be spelled exactly as the pattern writes it (padding).
    std::string spelled = std::to_string(v);
    if (spelled.size() < size_t(width)) spelled = std::string(size_t(width) - spelled.size(), fill) + spelled;
    return spelled == num ? int(v) : -1;
}

std::string framePath(const std::string& pattern, int index) {
    return FramePattern::parse(pattern).path(index);
}

std::vector<int> scanSequence(const std::string& pattern) {
    FramePattern p = FramePattern::parse(pattern);
    fs::path dir = fs::path(pattern).parent_path();
    if (fs::path(p.prefix).parent_path() != dir)
        throw RuntimeError("\"" + pattern + "\": the frame number must be in the file name");
    if (dir.empty()) dir = ".";
    std::vector<int> found;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return found;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
        checkInterrupt();
        std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        int f = p.match(name);
        if (f == -2)
            throw InputError({(dir / name).string(), 0, 0}, "",
                             fmt::format("frame numbers above {} are not read (is it a stray file?)", MAX_FRAME_NUMBER));
        if (f >= 0) found.push_back(f);
    }
    if (ec) throw RuntimeError(dir.string() + ": cannot list the folder: " + ec.message());
    std::sort(found.begin(), found.end());
    return found;
}

}  // namespace j4d
