// libFuzzer target: a scene file's bytes -> loadSceneText, then (for a valid scene) a tiny render
// and a round trip through `sample`'s YAML, which must load again. Writes no files.

#include <cstdlib>

#include "fuzz_common.h"
#include "render/renderer.h"
#include "scene/params.h"
#include "timeline/scene_doc.h"
#include "timeline/yaml_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace j4d;
    SceneDoc doc;
    try {
        doc = loadSceneText(fuzz::text(data, size), "fuzz.yaml");
    } catch (const InputError&) {
        return 0;
    }
    // A scene that validated must survive `julia4d sample`'s YAML unchanged in meaning.
    SceneDoc again = loadSceneText(sceneToYaml(doc.scene), "fuzz-sample.yaml");
    if (sceneToYaml(again.scene) != sceneToYaml(doc.scene)) std::abort();
    RenderOptions opt;
    opt.threads = 1;
    Image img = render(fuzz::tiny(doc.scene), opt);
    (void)img;
    return 0;
}
