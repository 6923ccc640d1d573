#!/usr/bin/env bash
# ctest video_banding: the default H.264 of a short orbit of the default scene keeps its
# background gradient (scripts/measure-banding.py --check: flat luma runs, chroma levels,
# I-frame breathing), measured on the real encoder's output decoded by ffmpeg (the old settings,
# x264's defaults on RGB-dithered frames, give a median flat run of 50 px and more); and
# --quality master gives a 10-bit H.265 stream.
#   tests/io/banding_test.sh JULIA4D SOURCE_DIR
# 320x180 keeps the gradient's code values (the background spans the same range at any size);
# 10 fps puts an I-frame at frame 20 (the keyframe interval is two seconds).
set -euo pipefail
julia="$1"
root="$2"
command -v ffprobe >/dev/null && /usr/bin/python3 -c 'import numpy' 2>/dev/null || {
  echo "SKIPPED: needs ffmpeg and Debian's python3-numpy"; exit 77; }
t="$(mktemp -d)"
trap 'rm -rf "$t"' EXIT
cat >"$t/orbit.yaml" <<'YAML'
fps: 10
frames: 24
fractal: {mu: [-0.2, 0.8, 0, 0]}
image: {width: 320, height: 180}
tracks:
  camera.rotate.xz:
    - {frame: 0, value: 0, interp: linear}
    - {frame: 24, value: 48}
YAML
"$julia" animate "$t/orbit.yaml" -q -o "$t/a_%05d.exr" --passes none
"$julia" animate "$t/orbit.yaml" -q -o "$t/web.mp4"
/usr/bin/python3 "$root/scripts/measure-banding.py" "$t/web.mp4" --alpha "$t/a_%05d.exr" --check
# master: 10-bit H.265 that ffmpeg decodes whole (no dither to measure: 10 bits need none).
"$julia" animate "$t/orbit.yaml" -q -o "$t/master.mp4" --quality master --frames 0-3
fmt="$(ffprobe -v error -count_frames -select_streams v:0 \
  -show_entries stream=codec_name,profile,pix_fmt,nb_read_frames -of csv=p=0 "$t/master.mp4")"
echo "master: $fmt"
[[ "$fmt" == "hevc,Main 10,yuv420p10le,4" ]] || { echo "FAILED: --quality master gave $fmt"; exit 1; }
