#pragma once
// `julia4d studio`: flags and the command (the server lives in src/studio/).

#include <CLI/CLI.hpp>

#include "studio/server.h"

namespace j4d::cli {

/// Adds the studio subcommand, parsing into `o`.
CLI::App* addStudioCommand(CLI::App& app, studio::StudioOptions& o);
int studioCommand(const studio::StudioOptions& o);

}  // namespace j4d::cli
