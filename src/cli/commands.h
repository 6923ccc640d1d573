#pragma once
// The subcommands; main() parses flags into these option structs and calls them.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/interrupt.h"
#include "io/frame_sequence.h"
#include "io/video.h"

namespace j4d {
struct Timeline;
struct AnimationStats;
class ProgressReporter;
}

namespace j4d::cli {

/// Where errors in command-line flags are reported: "command line: error: --frames: ...".
inline const SourceLoc CMDLINE{"command line", 0, 0};

/// Set by SIGINT/SIGTERM; long-running commands stop cleanly when it is true (core/interrupt.h).
inline std::atomic<bool>& g_interrupted = g_interruptRequested;

/// Loads a timeline, prints its warnings, applies --set overrides and validates the base scene;
/// each command then validates the frames it renders (Timeline::validateFrames, frameScene).
Timeline loadWithSets(const std::string& file, const std::vector<std::string>& sets);

/// Command-line checks that throw InputError(CMDLINE, flag, ...) before anything is created.
FramePattern checkFramePattern(const std::string& pattern, const std::string& flag);
void checkOutputPath(const std::string& path, const std::string& flag);
void checkVideoFlags(const std::string& output, const VideoOptions& o);

/// A file a command reads or writes, for checkDistinctPaths(); `flag` names it in messages
/// ("--stats", "timeline", "audio").
struct NamedPath {
    std::string flag, path;
    enum Kind {
        Input,        // a file read
        InputFrames,  // a frame pattern read (encode)
        Output,       // a file written
        Frames,       // a frame pattern written: every name it spells
        Folder,       // --keep-frames: the folder, and the frame_%05d.png names in it
    } kind;
};
/// Exit 2 (InputError at the output's flag) when two outputs, or an output and an input, are one
/// file: the same path, the same device and inode, or a file that is one of a pattern's frames.
/// Commands call it before writing anything. "-" (stdout) and devices are never compared.
void checkDistinctPaths(const std::vector<NamedPath>& paths);
/// A loaded timeline's input files: itself (as `flag`), its scene: and its audio:.
std::vector<NamedPath> timelineInputs(const Timeline& tl, const std::string& flag);

/// The encoder flags animate and encode share.
struct VideoFlags {
    std::string codec, preset, pixFmt;
    std::string quality;     // web (default) | master
    std::string audioCodec;  // the soundtrack's, when the timeline has `audio:`
    bool noAudio = false;    // a silent video even when the timeline has `audio:`
    int crf = -1;
    long bitrate = 0;
};
VideoOptions videoOptions(const VideoFlags& f, double fps);
/// The timeline's soundtrack for a video whose first frame is `firstFrame` (none without
/// `audio:` or with --no-audio); checks --audio-codec against the container (cli/soundtrack.cpp).
SoundtrackOptions soundtrackFor(const struct Timeline& tl, const VideoFlags& f, const std::string& output,
                                int firstFrame);

struct RenderArgs {
    std::string scene;
    std::string output;
    int width = -1, height = -1;  // -1 = from the scene
    std::vector<std::string> sets;
    int threads = 0;
    std::string statsFile;
    std::string pixel;           // "x,y": print the march trace of one pixel
    std::string passes = "all";  // EXR channels besides R G B A Z: all | none
    int frame = -1;              // a timeline's frame (-1: a scene file, or frame 0 of a timeline)
};
int renderCommand(const RenderArgs& a);

struct AnimateArgs {
    std::string timeline;
    std::string output;
    std::string frames;  // "A-B"
    std::string shard;   // "I/N"
    bool resume = false;
    bool preview = false;
    bool quiet = false;
    int threads = 0;
    std::vector<std::string> sets;
    std::string statsFile;
    VideoFlags video;
    std::string keepFrames;
    std::string passes = "all";  // EXR frames: all | none
};

/// Whether an output gets the compositing passes: --passes is all or none (anything else is an
/// input error), and only EXR files carry them.
bool wantPasses(const std::string& passes, const std::string& output);
int animateCommand(const AnimateArgs& a);

/// What an animation runs with besides its flags; the Python module (src/python/) gives its own.
struct AnimateHooks {
    const std::atomic<bool>* cancel = &g_interrupted;  // stop after the frame in hand when true
    /// Unset: progress on stderr (none with --quiet). Else makes the reporter for that many
    /// frames, which must outlive the call.
    std::function<ProgressReporter&(int frames)> progress;
    AnimationStats* stats = nullptr;  // filled in when given
};
/// animateCommand with the timeline from `load`, called after the output flags are checked.
int animateTimeline(const AnimateArgs& a, const std::function<Timeline()>& load, const AnimateHooks& hooks);
struct MeshArgs {
    std::string scene;
    std::string output;          // .ply .obj .stl (a mesh) or .vdb (a volume)
    std::vector<std::string> sets;
    int resolution = 256;        // voxels along the longest side of the set's box
    double sizeMm = 0;           // > 0: scale the mesh to this many millimetres
    double minIsland = 0;        // drop parts below this fraction of the largest part's volume
    bool noColors = false;
    std::string grids = "both";  // .vdb: sdf | density | both
    int threads = 0;
    bool quiet = false;
};
int meshCommand(const MeshArgs& a);

int validateCommand(const std::string& timeline);
int sampleCommand(const std::string& timeline, int frame, bool preview);

struct SheetArgs {
    std::string timeline, output;
    int count = 12, columns = 4, thumbWidth = 320, threads = 0;
    bool preview = true;
};
int sheetCommand(const SheetArgs& a);

struct EncodeArgs {
    std::string pattern, output;
    double fps = 30;
    VideoFlags video;
    int start = -1;  // -1 = the lowest frame number found
    bool quiet = false;
    std::string timeline;  // take fps and the frame count (0..N-1, all required) from it
};
int encodeCommand(const EncodeArgs& a);

int probeCommand(const std::string& video);
int keysCommand();

struct BenchArgs {
    int threads = 0;
    int repeats = 3;
    bool quick = false;
    std::string povray;          // path of the povray binary to compare against ("" = skip)
    std::string rows;            // only the scenes whose name matches this regex ("" = all)
    std::string json;            // write the results here as JSON ("" = no)
    std::string compare;         // an earlier --json file: print the ratio against it ("" = no)
    int animationFrames = 300;   // frames of the animation rows (0 = skip them)
    std::string ab;              // another julia4d binary: time both, row by row, interleaved ("" = no)
    int rounds = 5;              // --ab: rounds of both sides
};
int benchCommand(const BenchArgs& a);

}  // namespace j4d::cli
