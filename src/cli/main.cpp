// julia4d: command-line front end. Parses flags and hands over to cli/commands.cpp.

#include <oneapi/tbb/global_control.h>
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <csignal>
#include <fmt/format.h>
#include <iostream>
#include <regex>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/studio.h"
#include "core/error.h"
#include "core/log.h"
#include "io/frame_sequence.h"
#include "io/modules.h"
#include "io/temp_file.h"
#include "io/video.h"

using namespace j4d;

// The first SIGINT/SIGTERM asks the run to stop (core/interrupt.h: the loops see the flag, the
// watchdog bounds the wait; a video stays playable); a second one aborts at once: the temporaries
// being written are removed, so nothing half-written is left under any name, and the status is 130.
static void onSignal(int) {
    if (!requestInterrupt()) {
        removeRegisteredTemporaries();
        static const char msg[] = "julia4d: aborted\n";
        [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
        ::_exit(130);
    }
}

/// CLI11's own errors in the one shape: "command line: error: --flag: message".
static std::string cliMessage(const CLI::ParseError& e) {
    std::string m = e.what();
    if (auto n = m.find('\n'); n != std::string::npos) m.resize(n);
    std::smatch g;
    static const std::regex required(R"(^(\S+) is required$)"),
        unexpected(R"(^The following arguments? (?:was|were) not expected: (.*)$)");
    static const std::regex convert(R"(^Could not convert: (\S+) = (.*)$)");
    if (std::regex_match(m, g, convert))
        m = g[1].str() + ": expected a number in its range, got \"" + g[2].str() + "\"";
    else if (std::regex_match(m, g, required))
        m = g[1].str() + ": is required";
    else if (std::regex_match(m, g, unexpected)) {
        // CLI11 lists the extras last first ("2 --bar 1 --foo"): name the first one given.
        const std::string extras = g[1].str();
        m = extras.substr(extras.find_last_of(' ') + 1) + ": not expected here (see --help)";
    }
    else if (m == "A subcommand is required")
        m = "command: expected one of render animate mesh validate sample sheet encode probe keys bench";
    return "command line: error: " + m;
}

static void addVideoFlags(CLI::App* cmd, cli::VideoFlags& v) {
    cmd->add_option("--codec", v.codec, "video codec: h264 h265 vp9 av1 prores ffv1");
    cmd->add_option("--crf", v.crf, "constant rate factor (quality; lower is better): x264/x265 0-51, vp9/av1 0-63")
        ->check(CLI::Range(0, 63));
    cmd->add_option("--preset", v.preset, "encoder preset (x264/x265: ultrafast..veryslow; vp9/av1: cpu-used)");
    cmd->add_option("--bitrate", v.bitrate, "target bitrate in bits per second (instead of CRF)")
        ->check(CLI::Range(1L, 10'000'000'000L));
    cmd->add_option("--pix-fmt", v.pixFmt, "yuv420p (default), yuv444p, yuv420p10le, ...");
    cmd->add_option("--quality", v.quality,
                    "web (default: 8-bit H.264 tuned for smooth gradients) or master (10-bit H.265, ProRes 4444 "
                    "in .mov, 16-bit FFV1)");
    cmd->add_option("--audio-codec", v.audioCodec,
                    "soundtrack codec: aac (.mp4 .mov default), opus (.webm .mkv default), vorbis, flac, pcm");
    cmd->add_flag("--no-audio", v.noAudio, "leave the timeline's soundtrack out of the video");
}

static int run(int argc, char** argv) {
    const CLI::Range THREADS(0, 1024);
    CLI::App app{"julia4d " JULIA4D_VERSION " - ray-traces 4D quaternion Julia sets and animates them"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "julia4d " JULIA4D_VERSION);
    bool verboseFlag = false;
    app.add_flag("-v,--verbose", verboseFlag, "show what libav and OpenImageIO say (hidden by default)");
    app.fallthrough();  // --verbose after the command's name too

    cli::RenderArgs r;
    auto* render = app.add_subcommand("render", "render one still image of a scene");
    render->add_option("scene", r.scene, "scene file (YAML)")->required();
    render->add_option("-o,--output", r.output, "output image: .png, .tif, .exr or .jpg (not needed with --pixel)");
    render->add_option("--width", r.width, "override image.width (1-16384)")->check(CLI::Range(1, 16384));
    render->add_option("--height", r.height, "override image.height (1-16384)")->check(CLI::Range(1, 16384));
    render->add_option("--set", r.sets, "override a key: key.path=value (repeatable)")->take_all();
    render->add_option("--threads", r.threads, "worker threads (0 = all cores)")->check(THREADS);
    render->add_option("--stats", r.statsFile, "write render statistics as JSON");
    render->add_option("--pixel", r.pixel, "print the march of one pixel, given as x,y (and write -o if given)");
    render->add_option("--frame", r.frame, "of a timeline: the frame to render, with its motion blur (default 0)")
        ->check(CLI::NonNegativeNumber);
    render->add_option("--passes", r.passes, "EXR: all (N, P and the shading passes besides RGBAZ) or none");

    cli::AnimateArgs an;
    auto* animate = app.add_subcommand("animate", "render every frame of a timeline");
    animate->add_option("timeline", an.timeline, "timeline file (YAML)")->required();
    animate
        ->add_option("-o,--output", an.output,
                     "frames pattern (frames/f_%05d.png, .exr, .tif) or a video (" + videoExtensionList() + ")")
        ->required();
    animate->add_option("--frames", an.frames, "only frames A-B (inclusive)");
    animate->add_option("--shard", an.shard, "only frames f with f mod N = I, given as I/N");
    animate->add_flag("--resume", an.resume, "skip frames already complete on disk");
    animate->add_flag("--preview", an.preview, "fast draft: quarter size, a quarter of the z-resolution");
    animate->add_flag("-q,--quiet", an.quiet, "no progress output");
    animate->add_option("--threads", an.threads, "worker threads (0 = all cores)")->check(THREADS);
    animate->add_option("--set", an.sets, "override a key in every frame: key.path=value")->take_all();
    animate->add_option("--stats", an.statsFile, "write animation statistics as JSON");
    addVideoFlags(animate, an.video);
    animate->add_option("--passes", an.passes, "EXR frames: all (N, P and the shading passes) or none");
    animate->add_option("--keep-frames", an.keepFrames, "also write the frames as PNG into this folder");

    cli::MeshArgs me;
    auto* mesh = app.add_subcommand("mesh", "mesh the set's 3D slice (.ply .obj .stl) or write it as a volume (.vdb)");
    mesh->add_option("scene", me.scene, "scene file (YAML)")->required();
    mesh->add_option("-o,--output", me.output, "output: .ply, .obj, .stl or .vdb")->required();
    mesh->add_option("--resolution", me.resolution, "voxels along the longest side of the set's box (16-4096)")
        ->check(CLI::Range(16, 4096));
    mesh->add_option("--size-mm", me.sizeMm, "scale the mesh so its longest side is this many mm (0.1-100000)")
        ->check(CLI::Range(0.1, 100000.0));
    mesh->add_option("--min-island", me.minIsland, "drop parts below this fraction of the largest part's volume (0-1)")
        ->check(CLI::Range(0.0, 1.0));
    mesh->add_flag("--no-colors", me.noColors, "no vertex colours");
    mesh->add_option("--grids", me.grids, ".vdb: sdf (level set \"surface\"), density (fog) or both");
    mesh->add_option("--set", me.sets, "override a key: key.path=value (repeatable)")->take_all();
    mesh->add_option("--threads", me.threads, "worker threads (0 = all cores)")->check(THREADS);
    mesh->add_flag("-q,--quiet", me.quiet, "no progress output");

    std::string validateFile;
    auto* validate = app.add_subcommand("validate", "check a timeline (or scene) without rendering");
    validate->add_option("timeline", validateFile, "timeline or scene file")->required();

    std::string sampleFile;
    int sampleFrame = 0;
    bool samplePreview = false;
    auto* sample = app.add_subcommand("sample", "print the interpolated scene of one frame as YAML");
    sample->add_option("timeline", sampleFile, "timeline file")->required();
    sample->add_option("--frame", sampleFrame, "frame number")->required()->check(CLI::Range(0, MAX_FRAME_NUMBER));
    sample->add_flag("--preview", samplePreview, "the scene --preview would render");

    cli::SheetArgs sh;
    auto* sheet = app.add_subcommand("sheet", "contact sheet of thumbnails at evenly spaced frames");
    sheet->add_option("timeline", sh.timeline, "timeline file")->required();
    sheet->add_option("-o,--output", sh.output, "output image")->required();
    sheet->add_option("--count", sh.count, "number of thumbnails (1-1000)")->check(CLI::Range(1, 1000));
    sheet->add_option("--columns", sh.columns, "thumbnails per row (1-100)")->check(CLI::Range(1, 100));
    sheet->add_option("--thumb-width", sh.thumbWidth, "thumbnail width in pixels (8-4096)")->check(CLI::Range(8, 4096));
    sheet->add_option("--threads", sh.threads, "worker threads (0 = all cores)")->check(THREADS);

    cli::EncodeArgs en;
    auto* encode = app.add_subcommand("encode", "encode an image sequence into a video");
    encode->add_option("pattern", en.pattern, "frames pattern, e.g. 'frames/frame_%05d.png'")->required();
    encode->add_option("-o,--output", en.output, "output video")->required();
    encode->add_option_function<std::string>(
        "--fps",
        [&en](const std::string& v) {
            // A number or a rational such as 24000/1001 or 30000/1001.
            double num = 0, den = 1;
            size_t slash = v.find('/');
            auto number = [](const std::string& t, double& out) {
                auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
                return !t.empty() && ec == std::errc() && end == t.data() + t.size() && std::isfinite(out);
            };
            bool ok = number(v.substr(0, slash), num) &&
                      (slash == std::string::npos || number(v.substr(slash + 1), den)) && den > 0;
            if (!ok || !(num / den > 0) || num / den > MAX_FPS)
                throw CLI::ValidationError("--fps", fmt::format("expected a rate above 0 and at most {} (30, 29.97 or "
                                                                "30000/1001), got \"{}\"",
                                                                MAX_FPS, v));
            en.fps = num / den;
        },
        fmt::format("frames per second, above 0 and at most {} (a rational like 30000/1001 is fine)", MAX_FPS));
    encode->add_option("--start", en.start, "number of the first frame")->check(CLI::Range(0, MAX_FRAME_NUMBER));
    addVideoFlags(encode, en.video);
    encode->add_flag("-q,--quiet", en.quiet, "no progress output");
    encode->add_option("--timeline", en.timeline, "take fps and frame count from this timeline (every frame required)");

    auto* keys = app.add_subcommand("keys", "list every scene key with its default and meaning");

    std::string probeFile;
    auto* probe = app.add_subcommand("probe", "decode a video and print its frames, rate, size and colour tags");
    probe->add_option("video", probeFile, "video file")->required();

    cli::BenchArgs b;
    auto* bench = app.add_subcommand("bench", "time the benchmark scenes");
    bench->add_option("--threads", b.threads, "worker threads (0 = all cores)")->check(THREADS);
    bench->add_option("--repeats", b.repeats, "timed runs per scene (the best is reported)")->check(CLI::Range(1, 100));
    bench->add_flag("--quick", b.quick, "small images, one run (a smoke test)");
    bench->add_option("--povray", b.povray, "also time POV-Ray's julia_fractal (path to povray)");
    bench->add_option("--rows", b.rows, "only the scenes whose name matches this regular expression");
    bench->add_option("--json", b.json, "also write the results as JSON to this file");
    bench->add_option("--compare", b.compare, "an earlier --json file: print each row's speed-up against it");
    bench->add_option("--animation-frames", b.animationFrames, "frames of the animation rows (0 = skip them)")
        ->check(CLI::Range(0, 3000));
    auto* ab = bench->add_option("--ab", b.ab,
                                 "another julia4d binary: both run the scene rows in turn, --rounds times; "
                                 "prints each row's speed-up of this build over it");
    bench->add_option("--rounds", b.rounds, "--ab: rounds of both builds (each keeps its best)")
        ->check(CLI::Range(1, 100))
        ->needs(ab);
    ab->excludes(bench->get_option("--compare"))->excludes(bench->get_option("--povray"));

    studio::StudioOptions st;
    auto* studio = app.add_subcommand("studio", "explore a timeline or scene in the browser and keyframe it live");
    studio->add_option("file", st.file, "timeline or scene file (YAML); none = a new timeline in this folder");
    studio->add_option("--port", st.port, "TCP port (0 = any free one)");
    studio->add_option("--host", st.host, "address to listen on (default 127.0.0.1; others print a warning)");
    studio->add_option("--threads", st.threads, "render threads (0 = all cores)")->check(THREADS);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
        std::cerr << cliMessage(e) << "\n";
        return 2;
    }

    // A flag given an empty value (--shard "", --stats "") is a mistake, not the flag left out:
    // the command would otherwise run as if it were absent.
    for (const CLI::App* sub : app.get_subcommands())
        for (const CLI::Option* o : sub->get_options()) {
            if (o->count() == 0 || o->get_type_size_max() == 0) continue;  // absent, or a plain flag
            for (const std::string& v : o->results())
                if (v.empty()) {
                    std::cerr << "command line: error: " << o->get_name() << ": expected a value, got an empty one\n";
                    return 2;
                }
        }

    setVerbose(verboseFlag);
    startInterruptWatchdog(removeRegisteredTemporaries);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    // Past a file size limit (ulimit -f) a write fails with EFBIG and is reported as the I/O
    // error it is (exit 1, one line, temporaries removed) instead of the signal killing us.
    std::signal(SIGXFSZ, SIG_IGN);
    try {
        if (*studio) return cli::studioCommand(st);  // a signal is how the studio is stopped
        auto run = [&]() -> int {
            if (*render) return cli::renderCommand(r);
            if (*animate) return cli::animateCommand(an);
            if (*validate) return cli::validateCommand(validateFile);
            if (*mesh) return cli::meshCommand(me);
            if (*sample) return cli::sampleCommand(sampleFile, sampleFrame, samplePreview);
            if (*sheet) return cli::sheetCommand(sh);
            if (*encode) return cli::encodeCommand(en);
            if (*bench) return cli::benchCommand(b);
            if (*probe) return cli::probeCommand(probeFile);
            if (*keys) return cli::keysCommand();
            return 0;
        };
        const int status = run();
        // A signal after the last check (while the output was written, say): what was written
        // is whole, but the run was asked to stop and says so.
        if (status == 0 && interruptRequested()) throw Interrupted();
        return status;
    } catch (const InputError& e) {
        std::cerr << e.what() << "\n";
        return 2;
    } catch (const Interrupted&) {
        std::cerr << "julia4d: interrupted\n";
        return 130;
    } catch (const ModuleError& e) {  // an installation problem: a module beside julia4d is missing
        std::cerr << "julia4d: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "julia4d: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}

int main(int argc, char** argv) {
    // TBB's worker threads are joined before the process exits (tbb::finalize), so none of them is
    // still exiting while static destructors and LeakSanitizer's exit-time check run (its tracer
    // can crash on a thread that is exiting at that moment).
    tbb::task_scheduler_handle workers{tbb::attach{}};
    const int status = run(argc, argv);
    tbb::finalize(workers, std::nothrow);
    return status;
}
