#!/usr/bin/env bash
# ctest ci_scripts: the CI guards themselves (scripts/check-layering.sh and
# scripts/check-test-names.sh) pass a clean input and catch each kind of violation. ctest runs
# both on this checkout too (the layering and test_names entries in CMakeLists.txt).
#   tests/ci_scripts_test.sh SOURCE_DIR
set -uo pipefail
root="$1"
t="$(mktemp -d)"
trap 'rm -rf "$t"' EXIT
failures=0
expect() {  # expect STATUS PATTERN -- command...: exit status and a line of its output
  local want="$1" pattern="$2"; shift 3
  local out status
  out="$("$@" 2>&1)"; status=$?
  if [[ $status != "$want" ]] || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAILED: $* (exit $status, wanted $want and /$pattern/):"; echo "$out"; failures=$((failures + 1))
  fi
}

# A small tree that keeps every rule.
mk() { mkdir -p "$(dirname "$t/$1")"; printf '%s\n' "$2" >>"$t/$1"; }
tree() {
  rm -rf "$t/src"
  mk src/core/error.h '#pragma once'
  mk src/math/vec4.h '#include "core/error.h"'
  mk src/scene/scene.h '#include "math/vec4.h"'
  mk src/fractal/julia.h '#include "scene/scene.h"'
  mk src/render/march.cpp '#include "fractal/julia.h"'
  mk src/render/march.cpp '#include "core/error.h"'
  mk src/render/march.cpp '// YAML::Node is not used here (a comment)'
  mk src/timeline/yaml_scene.cpp '#include <yaml-cpp/yaml.h>'
  mk src/timeline/yaml_scene.cpp 'YAML::Node n;'
  mk src/timeline/timeline.cpp '#include "scene/scene.h"'
  mk src/io/image_oiio.cpp '#include <OpenImageIO/imageio.h>'
  mk src/io/image_io.cpp '#include "io/image_module.h"'
  mk src/io/av_video.cpp '#include <libavcodec/avcodec.h>'
  mk src/io/av_video.cpp 'AVFrame* f = av_frame_alloc();'
  mk src/io/av_audio_decode.cpp 'SwsContext* s = sws_getContext(1);'
  mk src/io/video.cpp '#include "io/av_module.h"'
  mk src/pipeline/animation.cpp '#include "render/march.h"'
  mk src/pipeline/animation.cpp '#include "timeline/timeline.h"'
  mk src/pipeline/animation.cpp '#include "io/video.h"'
  mk src/studio/server.cpp '#include "pipeline/animation.h"'
  mk src/studio/http_server.cpp '#include <httplib.h>'
  mk src/studio/http_server.cpp 'httplib::Server svr;'
  mk src/cli/main.cpp '#include "studio/server.h"'
  mk src/io/png_write.cpp '#include <png.h>'
  mk src/io/png_write.cpp 'png_write_info(png, info);'
  mk src/cli/main.cpp '#include <CLI/CLI.hpp>'
  mk src/python/module.cpp '#include "cli/commands.h"'
  mk src/python/module.cpp '#include "pipeline/animation.h"'
}
layering="$root/scripts/check-layering.sh"
tree
expect 0 'check-layering: ok' -- "$layering" "$t/src"

tree; mk src/scene/params.cpp '#include "render/camera.h"'
expect 1 'src/scene/params.cpp:1: module .scene. includes "render/camera.h"' -- "$layering" "$t/src"
tree; mk src/io/frame_sink.h '#include "timeline/timeline.h"'
expect 1 'src/io/frame_sink.h:1: module .io. includes' -- "$layering" "$t/src"
tree; mk src/cli/render.cpp '#include "render/depth_pass.h"'
expect 1 'src/cli/render.cpp:1: a render-private header outside src/render' -- "$layering" "$t/src"
tree; mk src/render/depth_pass.cpp '#include "render/orbit-inl.h"'
expect 1 'src/render/depth_pass.cpp:1: a per-target render/\*-inl.h outside' -- "$layering" "$t/src"
tree; mk src/render/cone_simd.cpp '#include <hwy/foreach_target.h>'
mk src/render/cone_simd.cpp '#include "render/orbit-inl.h"'
mk src/render/renderer.cpp '#include "render/depth_pass.h"'
expect 0 'check-layering: ok' -- "$layering" "$t/src"
tree; mk src/render/renderer.cpp '#include "pipeline/animation.h"'
expect 1 'src/render/renderer.cpp:1: module .render.' -- "$layering" "$t/src"
tree; mk src/pipeline/x.cpp '#include "studio/server.h"'
expect 1 'src/pipeline/x.cpp:1: module .pipeline.' -- "$layering" "$t/src"
tree; mk src/cli/x.cpp '#include "python/interruptible.h"'
expect 1 'src/cli/x.cpp:1: module .cli. includes "python/interruptible.h"' -- "$layering" "$t/src"
tree; mk src/render/march.cpp '#include <yaml-cpp/yaml.h>'
expect 1 'src/render/march.cpp:4: yaml-cpp outside' -- "$layering" "$t/src"
tree; mk src/timeline/timeline.cpp 'YAML::Node n;'
expect 1 'src/timeline/timeline.cpp:2: yaml-cpp outside' -- "$layering" "$t/src"
tree; mk src/io/av_video.cpp 'OIIO::ImageBuf b;'
expect 1 'src/io/av_video.cpp:3: OpenImageIO outside src/io/image_oiio' -- "$layering" "$t/src"
# The executable's halves of the modules (they load them, src/io/modules.h) see neither library.
tree; mk src/io/image_io.cpp '#include <OpenImageIO/imageio.h>'
expect 1 'src/io/image_io.cpp:2: OpenImageIO outside src/io/image_oiio' -- "$layering" "$t/src"
tree; mk src/io/video.cpp 'AVFrame* f;'
expect 1 'src/io/video.cpp:2: libav outside src/io/av_' -- "$layering" "$t/src"
tree; mk src/io/audio_mux.h 'struct AVFormatContext;'
expect 1 'src/io/audio_mux.h:1: libav outside' -- "$layering" "$t/src"
tree; mk src/core/image.cpp '#include <OpenImageIO/imageio.h>'
expect 1 'src/core/image.cpp:1: OpenImageIO outside' -- "$layering" "$t/src"
tree; mk src/io/image_oiio.cpp 'AVPacket* p;'
expect 1 'src/io/image_oiio.cpp:2: libav outside' -- "$layering" "$t/src"
tree; mk src/fractal/julia.h '#include <libswscale/swscale.h>'
expect 1 'src/fractal/julia.h:2: libav outside' -- "$layering" "$t/src"
tree; mk src/studio/server.cpp '#include <httplib.h>'
expect 1 'src/studio/server.cpp:2: cpp-httplib outside src/studio/http_' -- "$layering" "$t/src"
tree; mk src/cli/main.cpp 'httplib::Client c;'
expect 1 'src/cli/main.cpp:3: cpp-httplib outside' -- "$layering" "$t/src"
tree; mk src/io/image_io.cpp 'png_set_IHDR(p, i, 1, 1, 8, 2, 0, 0, 0);'
expect 1 'src/io/image_io.cpp:2: libpng outside src/io/png_' -- "$layering" "$t/src"
tree; mk src/render/shading.cpp '#include <png.h>'
expect 1 'src/render/shading.cpp:1: libpng outside' -- "$layering" "$t/src"
tree; mk src/gizmo/a.cpp '#include "core/error.h"'
expect 1 "unknown module 'gizmo'" -- "$layering" "$t/src"

# Test names: a stand-in for julia4d_tests --list-test-names-only.
names() { printf '#!/bin/sh\nprintf "%%s\\n" %s\n' "$*" >"$t/tests"; chmod +x "$t/tests"; }
guard="$root/scripts/check-test-names.sh"
names "'plain name: with (punctuation) and x.y=z'" "'another one'"
expect 0 'ok \(2 test cases\)' -- "$guard" "$t/tests"
names "'fine'" "'H.264 in MP4; BT.709 tags'"
expect 1 'unsafe test name "H.264 in MP4; BT.709 tags"' -- "$guard" "$t/tests"
for bad in 'a; b' 'ends in \' '~negated' '--looks-like-a-flag' '*wild' 'wild*'; do
  names "'$bad'"
  expect 1 'unsafe test name' -- "$guard" "$t/tests"
done
# A bracket reads as a tag: refused (the suite's names hold none).
for bad in 'a [b]' 'x]'; do
  names "'$bad'"
  expect 1 "unsafe test name .*read as a tag" -- "$guard" "$t/tests"
done
# CatchAddTests.cmake escapes ',': accepted, but not with --strict.
for strict in 'a, b'; do
  names "'$strict'"
  expect 0 'ok \(1 test cases\)' -- "$guard" "$t/tests"
  expect 1 'unsafe test name.*--strict' -- "$guard" --strict "$t/tests"
done
printf '#!/bin/sh\necho "a; b"\nexit 2\n' >"$t/tests"  # Catch2 exits with the count
expect 1 'unsafe test name "a; b"' -- "$guard" "$t/tests"
printf '#!/bin/sh\necho fine\nkill -SEGV $$\n' >"$t/tests"
expect 1 'failed \(exit 139\)' -- "$guard" "$t/tests"
expect 1 'failed \(exit 127\)' -- "$guard" "$t/no-such-binary"
printf '#!/bin/sh\n' >"$t/tests"
expect 1 'lists no tests' -- "$guard" "$t/tests"

((failures == 0)) && echo "ci_scripts: all checks behave" || exit 1
