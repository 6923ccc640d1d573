#pragma once
// The interval each numeric scene key must lie in, as validateScene() checks it, for listings
// (the Python module's keys()). The checks themselves stay in validateScene(); a test sets every
// key to each end of its interval and just past it (tests/python/test_keys.py).

#include <optional>
#include <string>

namespace j4d {

struct ParamRange {
    double lo, hi;                 // every component of the value; +-inf where unbounded
    bool loOpen = false, hiOpen = false;  // the end itself is refused
};

/// The key's interval, or nullopt where the value only has to be finite (or the key is an enum).
std::optional<ParamRange> paramRange(const std::string& path);

}  // namespace j4d
