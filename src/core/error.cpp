#include "core/error.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace j4d {

std::string SourceLoc::str() const {
    if (line <= 0) return file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string escapeText(std::string_view text, size_t maxChars) {
    static const char* HEX = "0123456789abcdef";
    std::string out;
    auto hex = [&](unsigned char c) {
        out += "\\x";
        out += HEX[c >> 4];
        out += HEX[c & 15];
    };
    size_t i = 0;
    while (i < text.size()) {
        if (i >= maxChars) {
            out += "...";
            break;
        }
        auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            out += "\\n";
        } else if (c == '\t') {
            out += "\\t";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c < 0x20 || c == 0x7f) {
            hex(c);
        } else if (c < 0x80) {
            out += char(c);
        } else {
            // A UTF-8 sequence: keep it when well formed, shortest form, and not a C1 control.
            size_t len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
            if (c >= 0xf5) len = 0;
            bool ok = len > 0 && i + len <= text.size();
            uint32_t cp = ok ? c & (0xff >> (len + 1)) : 0;
            for (size_t k = 1; ok && k < len; ++k) {
                auto d = static_cast<unsigned char>(text[i + k]);
                ok = (d & 0xc0) == 0x80;
                cp = (cp << 6) | (d & 0x3f);
            }
            ok = ok && !(cp >= 0x80 && cp < 0xa0) && !(len == 3 && cp < 0x800) && !(len == 4 && cp < 0x10000) &&
                 !(cp >= 0xd800 && cp < 0xe000) && cp <= 0x10ffff;
            if (ok) {
                out.append(text.substr(i, len));
                i += len;
                continue;
            }
            hex(c);
        }
        ++i;
    }
    return out;
}

static std::string format(const SourceLoc& loc, const std::string& key, const std::string& message) {
    std::string s = loc.str() + ": error: ";
    if (!key.empty()) s += key + ": ";
    return s + message;
}

static SourceLoc escaped(SourceLoc loc) {
    loc.file = escapeText(loc.file);
    return loc;
}

InputError::InputError(const SourceLoc& loc, const std::string& key, const std::string& message)
    : std::runtime_error(format(escaped(loc), escapeText(key, MAX_KEY_CHARS), escapeText(message))),
      m_loc(escaped(loc)),
      m_key(escapeText(key, MAX_KEY_CHARS)),
      m_message(escapeText(message)) {}

static size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    size_t bestDist = std::max<size_t>(2, word.size() / 3) + 1;
    for (const auto& c : candidates) {
        size_t d = editDistance(word, c);
        if (d < bestDist) {
            bestDist = d;
            best = c;
        }
    }
    return best;
}

std::string didYouMean(const std::string& word, const std::initializer_list<std::string>& candidates) {
    return didYouMean(word, std::vector<std::string>(candidates));
}

}  // namespace j4d
