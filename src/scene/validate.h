#pragma once
// Whole-scene validation: every key against its registry row (finite, within its range), then the
// rules that tie keys together or are not an interval.

#include <functional>
#include <string>

#include "scene/scene.h"

namespace j4d {

struct SourceLoc;

/// Checks every value of a Scene; throws InputError at locOf(key) for the first bad one.
void validateScene(const Scene& s, const std::function<SourceLoc(const std::string&)>& locOf);

}  // namespace j4d
