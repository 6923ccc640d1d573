#!/bin/bash
# The blur paths' criterion study (issue 36, round six; docs/performance.md, "The blur paths'
# criterion: cost against error"): cost and error of a variant of the motion-blur and
# depth-of-field thresholds against a 64-sample reference, scene by scene, at 640x360.
#
#   scripts/blur-study.sh ref BINARY                  # the references (64 samples, adaptive off)
#   scripts/blur-study.sh run BINARY NAME ['ENV ...'] # one variant: a row per scene
#   scripts/blur-study.sh perf BINARY NAME ['ENV ...']# its CPU time: perf stat -r 5, 1 thread
#
# A variant is the environment read by a build with scripts/blur-variants.patch applied
# (J4D_BPATH, J4D_BDEPTH, J4D_BDISC, J4D_BDISC_MEAN, J4D_BSLID, ...: see the patch's
# blur_variant_local.h); a plain build is the current criterion whatever the environment. Rows:
# scene, name, iterations (exact), pixels taking samples (%), samples a pixel, then
# scripts/refine-error.py's PSNR, largest error, 99.9th percentile, pixels off by more than
# 8/255; $EXTRA adds render options (e.g. "--set image.adaptive=false"). Files go to $STUDY
# (/tmp/blur-study). Non-PNG outputs need JULIA4D_MODULE_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${STUDY:-/tmp/blur-study}
mkdir -p "$dir"
here=$PWD
# The bench's orbit (src/cli/bench_scenes.cpp: "defaults, orbit 3 deg/frame, shutter 0.5"): the
# defaults turning 3 degrees a frame about the target; frame 10 is the bench's frame (rotate.xz 0).
cat > "$dir/orbit.yaml" <<YAML
scene: $here/examples/default.yaml
fps: 30
duration: 1
camera: {shutter: 0.5}
image: {width: 640, height: 360}
tracks:
  camera.rotate.xz:
    - {time: 0, value: -30, interp: linear}
    - {time: 1, value: 60}
YAML
# Held out: the same orbit with the shutter open the whole frame.
sed 's/shutter: 0.5/shutter: 1/' "$dir/orbit.yaml" > "$dir/orbit1.yaml"
scenes=${SCENES:-"orbit dof fly orbit1 cutlens"}
args() {
  case $1 in
    orbit) echo "$dir/orbit.yaml --frame 10" ;;
    orbit1) echo "$dir/orbit1.yaml --frame 10" ;;
    # the bench's "defaults, depth of field (far half)"
    dof) echo "examples/default.yaml --width 640 --height 360 --set camera.aperture=0.03 --set camera.focus_distance=2.3" ;;
    fly) echo "timelines/flythrough.yaml --frame 120 --width 640 --height 360 --set camera.shutter=0.5" ;;
    # held out: the cut-open set through a wide lens focused on its near side (docs' focus pull)
    cutlens) echo "examples/cut-open.yaml --width 640 --height 360 --set camera.aperture=0.06 --set camera.focus_distance=2.0" ;;
    # held out: the defaults focused behind the set (docs' focus pull, its far end)
    pull) echo "examples/default.yaml --width 640 --height 360 --set camera.aperture=0.06 --set camera.focus_distance=3.4" ;;
    # held out: the flight's frame 120 through a lens focused on its centre pixel's hit
    flylens) echo "timelines/flythrough.yaml --frame 120 --width 640 --height 360 --set camera.aperture=0.01 --set camera.focus_pixel=[320,180]" ;;
    # the bench's depth of field at the bench's own size (circles twice as many pixels)
    dof720) echo "examples/default.yaml --set camera.aperture=0.03 --set camera.focus_distance=2.3" ;;
    # held out: the fog look through a lens focused on the set's near side
    foglens) echo "examples/studio-fog.yaml --width 640 --height 360 --set camera.aperture=0.04 --set camera.focus_distance=2.4" ;;
    # held out: the defaults at mu (-1, 0.2) and 20 iterations (a detailed set) through a lens
    # focused on its near side: the grain of round eight (issue 36)
    lens20) echo "examples/default.yaml --width 640 --height 360 --set fractal.mu.r=-1 --set fractal.mu.i=0.2 --set fractal.max_iterations=20 --set camera.aperture=0.04 --set camera.focus_distance=2.4" ;;
    *) echo "unknown scene $1" >&2; exit 2 ;;
  esac
}
row=pixel
# shellcheck source=scripts/study-driver.sh
source scripts/study-driver.sh "$@"
