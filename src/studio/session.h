#pragma once
// The studio's state: the opened file and its folder, the timeline being edited (and its
// compiled form, what frames are rendered from), the live view's render slot, and the
// background `animate` jobs. Every method is safe to call from the server's threads.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <deque>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/audio.h"
#include "core/image.h"
#include "render/camera.h"
#include "scene/scene.h"
#include "studio/edit_timeline.h"
#include "studio/video_jobs.h"
#include "timeline/timeline.h"

namespace j4d::studio {

/// One rendered view for the page.
struct ViewImage {
    bool stale = false;  // a newer request superseded it (nothing rendered or sent)
    std::vector<unsigned char> png;   // a stored PNG, or (Encoding::Rgba) the bytes below
    std::vector<unsigned char> rgba;  // 8-bit sRGB as the PNG holds it, alpha 255: the canvas's own pixels
    int width = 0, height = 0;
    double renderMs = 0, encodeMs = 0;
    uint64_t iterations = 0;
    Camera camera;  // the frame the rays used (after camera.rotate), for panning on the page
};

class Session {
  public:
    /// Opens `file` (a timeline or a scene, relative to `root` or absolute inside it), or an
    /// empty timeline when file is "". `exe` is the julia4d binary (for animate jobs).
    Session(std::filesystem::path root, const std::string& file, std::string exe, int threads);
    ~Session();

    const std::filesystem::path& root() const { return m_root; }

    /// Opens another file of the folder (path checked with resolveUnder).
    void open(const std::string& relative);

    /// The page's state: file names, fps, frames, tracks and keys, the key registry.
    std::string stateJson();
    /// Every key's value at `frame` of the timeline.
    std::string sceneJson(int frame);

    /// The scene of timeline frame `frame`, exactly what `julia4d sample --frame` gives.
    Scene frameScene(int frame);

    /// Renders for the live view. Each page load is a client with its own counter: a newer
    /// request of a client cancels the render of its older one (another client's render is
    /// waited for, not cancelled), one superseded while it waited is answered stale without
    /// rendering, and one older than the client's latest when it arrives is refused
    /// (InputError): a reload or a second tab starts its own count and draws at once.
    /// The view comes in steps: Draft (previewScene), First (full size, one ray a pixel), Full.
    enum class Quality { Draft, First, Full };
    /// With `first`, a Full view with image.samples > 1 hands over its first step as soon as
    /// its own centre pass is shaded (what First gives), and then goes on to the antialiased
    /// image in the same render: the one-ray-a-pixel pass is not traced twice. `first` runs on
    /// the rendering thread, the render waiting; an Interrupted it throws cancels the render.
    using StepFn = std::function<void(const ViewImage&)>;
    /// Png: a stored PNG (createImageBitmap decodes it); Rgba: the pixels themselves, which the
    /// page puts on the canvas with no decode and no blob (putImageData).
    enum class Encoding { Png, Rgba };
    /// The scene at an offset in frames (RenderOptions::sceneAt): it opens the Full view's
    /// shutter, so camera.shutter blurs it as `render TIMELINE --frame` does.
    using SceneAt = std::function<Scene(double)>;
    /// waitMs > 0: after handing the first step over, the refinement waits (at most that long)
    /// for continueView of this client and counter, so that the page receives and draws the
    /// first step with both cores instead of sharing them with the render; a newer request of
    /// the client ends the wait (and cancels the render).
    ViewImage renderView(const std::string& client, uint64_t generation, const Scene& scene, Quality quality,
                         const StepFn& first = {}, Encoding encoding = Encoding::Png, int waitMs = 0,
                         SceneAt sceneAt = {});
    /// Timeline frame `frame` and its shutter's scenes, from one compiled timeline.
    std::pair<Scene, SceneAt> frameScenes(int frame);
    /// renderView of timeline frame `frame`, motion blur included: the same bits as `julia4d
    /// render TIMELINE --frame N` at Full quality.
    ViewImage renderFrame(const std::string& client, uint64_t generation, int frame, Quality quality);
    /// The page has drawn the first step of `generation`: its render goes on. False when no render
    /// of that client and counter waits (it is cancelled, done, or not there yet: then it does not wait).
    bool continueView(const std::string& client, uint64_t generation);
    /// renderView's first half, which never waits: refuses a counter older than the client's
    /// latest (InputError), makes it the latest and cancels the client's render in progress.
    /// A streamed answer calls it before its headers go out; renderView's own call then changes
    /// nothing, unless a newer request came meanwhile.
    void claimView(const std::string& client, uint64_t generation);
    ViewImage renderView(const std::string& client, uint64_t generation, const Scene& scene, bool draft) {
        return renderView(client, generation, scene, draft ? Quality::Draft : Quality::Full);
    }
    ViewImage renderView(uint64_t generation, const Scene& scene, Quality quality) {
        return renderView("", generation, scene, quality);
    }
    ViewImage renderView(uint64_t generation, const Scene& scene, bool draft) {
        return renderView("", generation, scene, draft);
    }
    /// When set, applied to every view's scene before it renders (fuzz/fuzz_studio.cpp keeps
    /// the renders tiny with it).
    std::function<Scene(const Scene&)> limitView;

    /// Keys `values` at `frame`; a track this creates is pinned at the frames keyed before
    /// (EditTimeline::setKeys), so they keep what they showed. Returns the paths skipped
    /// because a formula or audio track drives them.
    std::vector<std::string> setKeys(double frame, const std::vector<std::pair<std::string, std::string>>& values,
                                     Interp interp);
    void deleteKeys(double frame);
    void moveKeys(double from, double to);
    void setLength(double fps, int frames);
    /// Steps back / forward through the edits (saves do not clear them); false at either end.
    bool undo();
    bool redo();

    /// True if `relative` names an existing file other than the one this timeline was last
    /// opened from or saved to (the page confirms before overwriting it).
    bool wouldOverwrite(const std::string& relative);
    /// Writes the timeline YAML to `relative` (atomically) and makes it the save name.
    std::string save(const std::string& relative);
    /// How videos are rendered (the CLI gives animate's pipeline); unset, "Render video" fails.
    void setVideoRenderer(VideoRenderer r) { m_videos.setRenderer(std::move(r)); }
    /// Saves, then queues a render of the saved file into `output` (one job runs at a time).
    int startVideo(const std::string& saveAs, const std::string& output, bool preview);
    /// Cancels a queued or running video job (a running one closes a playable video).
    void cancelVideo(int id);
    std::string jobsJson();
    /// Cancels the running job (it finishes the frame in hand and closes the video), drops the
    /// queued ones, and waits.
    void stopJobs();

    // The graph editor, the look panel and the track forms (studio/session_editor.cpp).
    /// Applies `change` to a copy of the timeline and makes it current as one undo step (it
    /// throws, and the old timeline stays, when the change or the result is invalid).
    void edit(const std::function<void(EditTimeline&)>& change);
    /// Every track in full: keys with their bezier controls, formulas, audio bands.
    std::string tracksJson();
    /// Each numeric track's value at every frame, as the compiled timeline evaluates it.
    std::string curvesJson();
    /// The soundtrack's waveform (min and max over short pieces) and each audio track's envelope.
    std::string audioJson();
    /// The soundtrack's absolute path ("" = none).
    std::string soundtrack();

  private:
    std::shared_ptr<const Timeline> compiledFrame(int frame);  // the compiled timeline; throws when frame is outside it
    /// walled: the file came from a request, so what it references must be inside the folder.
    /// (The file named on the command line may use a base scene anywhere, like animate.)
    void load(const std::string& path, bool walled);
    void recompile(EditTimeline next);  // throws and keeps the old state when next is invalid
    void commit(EditTimeline next);     // recompile() as a new edit that undo can step back from
    std::string relative(const std::filesystem::path& full) const;

    std::filesystem::path m_root;
    std::string m_exe;
    int m_threads = 0;

    std::mutex m_mutex;  // guards everything below up to the render slot
    std::string m_opened, m_saveName;
    EditTimeline m_edit;
    std::shared_ptr<const Timeline> m_compiled;
    std::vector<std::string> m_warnings;
    std::deque<EditTimeline> m_undo, m_redo;
    uint64_t m_versions = 0, m_savedVersion = 0;
    std::shared_ptr<const AudioClip> m_clip;  // the soundtrack, decoded for its waveform
    std::string m_clipFile;

    std::mutex m_renderMutex;  // one render at a time: both cores go to the newest view
    // The view's image, rendered into afresh by every request (under m_renderMutex): a new image
    // a request mapped its huge pages afresh, and the kernel zeroed them, every time.
    Image m_view;
    std::mutex m_genMutex;
    struct Client {
        uint64_t latest = 0;  // the newest counter this client sent
        uint64_t used = 0;    // when it was last seen, to forget the oldest of many
    };
    std::map<std::string, Client> m_clients;
    uint64_t m_clientUses = 0;
    std::string m_currentClient;  // whose render runs now, and how to cancel it
    std::atomic<bool>* m_currentCancel = nullptr;
    // The first step's hand-over (guarded by m_genMutex): whose render waits, and whether the
    // page said go; continueView for a render not yet waiting is kept, so it does not wait.
    std::condition_variable m_stepWake;
    std::string m_goClient;
    uint64_t m_goGen = 0;

    VideoQueue m_videos;
};

/// A string as a JSON string literal (nlohmann_json: quotes, escapes, invalid UTF-8 replaced).
std::string jsonString(const std::string& s);
/// Every scene key's value as a JSON object: numbers, arrays, "auto", or choice names.
std::string sceneValuesJson(const Scene& s);
/// The camera frame the page pans with: {"right": [x,y,z,w], "up": [...], "forward": [...]}.
std::string cameraJson(const Camera& c);

}  // namespace j4d::studio
