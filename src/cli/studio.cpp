#include "cli/studio.h"

#include "cli/commands.h"
#include "core/error.h"
#include "io/image_io.h"

namespace j4d::cli {

CLI::App* addStudioCommand(CLI::App& app, studio::StudioOptions& o) {
    auto* cmd = app.add_subcommand("studio", "explore a timeline or scene in the browser and keyframe it live");
    cmd->add_option("file", o.file, "timeline or scene file (YAML); none = a new timeline in this folder");
    cmd->add_option("--port", o.port, "TCP port (0 = any free one)");
    cmd->add_option("--host", o.host, "address to listen on (default 127.0.0.1; others print a warning)");
    cmd->add_option("--threads", o.threads, "render threads (0 = all cores)");
    return cmd;
}

int studioCommand(const studio::StudioOptions& o) {
    if (o.port < 0 || o.port > 65535) throw InputError(CMDLINE, "--port", "expected 0-65535");
    if (o.host.empty()) throw InputError(CMDLINE, "--host", "expected an address");
    // The studio stops by itself on the flag (its jobs close their videos): no watchdog exit.
    OrderlyStop orderly;
    return studio::runStudio(o, g_interrupted);
}

}  // namespace j4d::cli
