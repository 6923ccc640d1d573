// libjulia4d_av.so's entry: the table of io/av_module.h, found by io/modules.cpp with dlsym.
#include "io/av_impl.h"

namespace j4d::detail {

namespace {

const AvModule TABLE = {
    {MODULE_ABI, JULIA4D_VERSION}, avCheckVideoOptions, avOpenVideo, avReadVideo, avDecodeAudioMono, avProbeAudio,
};

}  // namespace

}  // namespace j4d::detail

extern "C" __attribute__((visibility("default"))) const j4d::ModuleHeader* julia4d_av_module() {
    return &j4d::detail::TABLE.header;
}
