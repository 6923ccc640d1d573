// libFuzzer target: `--set key=value` parsing. Each line of the input is one --set option,
// applied in order to the default scene (at most 16), then the result is validated.

#include "fuzz_common.h"
#include "timeline/scene_doc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace j4d;
    const std::string text = fuzz::text(data, size);
    SceneDoc doc;
    try {
        size_t start = 0;
        for (int index = 1; index <= 16 && start <= text.size(); ++index) {
            size_t end = text.find('\n', start);
            if (end == std::string::npos) end = text.size();
            applyOverride(doc, text.substr(start, end - start), index);
            start = end + 1;
        }
        doc.validate();
    } catch (const InputError&) {
    }
    return 0;
}
