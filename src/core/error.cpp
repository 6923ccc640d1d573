#include "core/error.h"

#include <algorithm>
#include <vector>

namespace j4d {

std::string SourceLoc::str() const {
    if (line <= 0) return file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

static std::string format(const SourceLoc& loc, const std::string& key, const std::string& message) {
    std::string s = loc.str() + ": error: ";
    if (!key.empty()) s += key + ": ";
    return s + message;
}

InputError::InputError(const SourceLoc& loc, const std::string& key, const std::string& message)
    : std::runtime_error(format(loc, key, message)), m_loc(loc), m_key(key), m_message(message) {}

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
