// libjulia4d_av.so's entry: the table of io/av_module.h, found by io/modules.cpp with dlsym.
#include "io/av_impl.h"

#include <cstdarg>

#include "core/log.h"
#include "io/av_raii.h"

namespace j4d::detail {

namespace {

const AvModule TABLE = {
    {MODULE_ABI, JULIA4D_VERSION}, avCheckVideoOptions, avOpenVideo, avReadVideo, avDecodeAudioMono, avProbeAudio,
};

/// libav's messages go through julia4d's logger (core/log.h): hidden unless --verbose, so a
/// located error is the only line on stderr ("[wav @ 0x...] Cannot check for SPDIF" is not).
void logThroughJulia4d(void* avcl, int level, const char* format, va_list args) {
    if (level > av_log_get_level() || !verbose()) return;
    thread_local int printPrefix = 1;  // libav's own state for lines written in pieces
    char line[2048];
    av_log_format_line2(avcl, level, format, args, line, sizeof line, &printPrefix);
    logLibrary("libav", line);
}

}  // namespace

}  // namespace j4d::detail

extern "C" __attribute__((visibility("default"))) const j4d::ModuleHeader* julia4d_av_module() {
    static const bool logging = [] {
        av_log_set_level(j4d::verbose() ? AV_LOG_INFO : AV_LOG_ERROR);
        av_log_set_callback(j4d::detail::logThroughJulia4d);
        return true;
    }();
    (void)logging;
    return &j4d::detail::TABLE.header;
}
