#pragma once
// `julia4d studio`: the command (its flags are declared in cli/main.cpp with the others'; the
// server lives in src/studio/).

#include "studio/server.h"

namespace j4d::cli {

int studioCommand(const studio::StudioOptions& o);

}  // namespace j4d::cli
