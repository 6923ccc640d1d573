#include "cli/studio.h"

#include "cli/commands.h"
#include "core/error.h"
#include "io/image_io.h"

namespace j4d::cli {

int studioCommand(const studio::StudioOptions& o) {
    if (o.port < 0 || o.port > 65535) throw InputError(CMDLINE, "--port", "expected 0-65535");
    if (o.host.empty()) throw InputError(CMDLINE, "--host", "expected an address");
    // The studio stops by itself on the flag (its jobs close their videos): no watchdog exit.
    OrderlyStop orderly;
    return studio::runStudio(o, g_interrupted);
}

}  // namespace j4d::cli
