#include "cli/studio.h"

#include "cli/commands.h"
#include "core/error.h"
#include "io/audio_decode.h"
#include "io/image_io.h"
#include "timeline/timeline.h"

namespace j4d::cli {

int studioCommand(const studio::StudioOptions& options) {
    if (options.port < 0 || options.port > 65535) throw InputError(CMDLINE, "--port", "expected 0-65535");
    if (options.host.empty()) throw InputError(CMDLINE, "--host", "expected an address");
    studio::StudioOptions o = options;
    // "Render video" is `julia4d animate` in-process: the same checks, pipeline and encoder.
    o.renderVideo = [](const studio::VideoJobSpec& job, const std::atomic<bool>& cancel,
                       const std::function<ProgressReporter&(int)>& progress) {
        AnimateArgs a;
        a.timeline = job.timeline;
        a.output = job.output;
        a.preview = job.preview;
        a.threads = job.threads;
        a.quiet = true;
        AnimateHooks hooks;
        hooks.cancel = &cancel;
        hooks.progress = progress;
        return animateTimeline(a, [&] { return loadTimeline(job.timeline, decodeAudioMono); }, hooks);
    };
    // The studio stops by itself on the flag (its jobs close their videos) and exits with its own
    // status: the watchdog must never end it, not even between its return and the process's exit
    // (a stop that outlasted EXIT_BOUND_MS would otherwise race main's 0 with the watchdog's 130).
    holdOrderlyStopUntilExit();
    return studio::runStudio(o, g_interrupted);
}

}  // namespace j4d::cli
