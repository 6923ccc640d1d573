// libFuzzer target: a timeline file's bytes -> loadTimelineText under a virtual name in
// timelines/ (so `scene: ../examples/fig6.yaml` resolves), then every frame's scene is checked
// as `julia4d validate` does, for a bounded number of frames. Writes no files, renders nothing.

#include <regex>
#include <yaml-cpp/yaml.h>

#include "fuzz_common.h"
#include "timeline/timeline.h"

namespace {

// A `scene:` reference may only name a file beside the timeline or in examples/: the fuzzer
// must not read /dev/zero, /proc or the rest of the machine.
bool safeSceneRef(const std::string& text) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const std::exception&) {
        return true;  // the loader reports the syntax error itself
    }
    if (!root.IsMap()) return true;
    YAML::Node sc;
    try {
        sc = root["scene"];
    } catch (const std::exception&) {
        return false;
    }
    if (!sc || !sc.IsScalar()) return true;
    static const std::regex ok(R"((\.\./examples/)?[A-Za-z0-9_-][A-Za-z0-9_.-]*)");
    return std::regex_match(sc.Scalar(), ok);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace j4d;
    const std::string text = fuzz::text(data, size);
    if (!safeSceneRef(text)) return -1;  // -1: not added to the corpus
    try {
        Timeline tl = loadTimelineText(text, J4D_FUZZ_SOURCE_DIR "/timelines/fuzz.yaml");
        const int n = tl.frameCount;
        const int step = n > 64 ? n / 64 : 1;
        for (int f = 0; f < n; f += step) (void)tl.frameScene(f);
        (void)tl.frameScene(n - 1);
        (void)previewScene(tl.evaluate(0));
    } catch (const InputError&) {
    }
    return 0;
}
