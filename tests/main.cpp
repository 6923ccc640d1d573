#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "io/audio_decode.h"
#include "timeline/audio_track.h"

// Timelines with `audio:` decode through libav, as in the program (cli/main.cpp).
static const bool g_audioDecoderInstalled = (j4d::setAudioDecoder(j4d::decodeAudioMono), true);
