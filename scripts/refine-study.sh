#!/bin/bash
# The adaptive criterion's study (issue 36, round five; docs/performance.md, "The adaptive
# criterion: cost against error"): cost and error of a refinement variant against a 64-sample
# reference, scene by scene.
#
#   scripts/refine-study.sh ref BINARY                  # the references (64 samples, adaptive off)
#   scripts/refine-study.sh run BINARY NAME ['ENV ...'] # one variant: a row per scene
#   scripts/refine-study.sh perf BINARY NAME ['ENV ...']# its CPU time: perf stat -r 5, 1 thread
#
# A variant is the environment read by a build with scripts/refine-variants.patch applied
# (J4D_RC, J4D_RC_STOP, J4D_RD, J4D_RD_STOP, J4D_FIRST, J4D_SECOND, J4D_SECOND_EDGE, J4D_SELF,
# J4D_EDGE_STOP, J4D_STRONG, J4D_STRONG_D: see the patch's variant_local.h); a plain build is
# the current criterion whatever the environment. Rows: scene, name, iterations (exact),
# refined pixels (%), samples a refined pixel, then scripts/refine-error.py's PSNR, largest
# error, 99.9th percentile, pixels off by more than 8/255. Files go to $STUDY (/tmp/refine-study).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${STUDY:-/tmp/refine-study}
mkdir -p "$dir"
scenes=${SCENES:-"default fly cut mu20 close"}
args() {
  case $1 in
    default) echo "examples/default.yaml" ;;  # 1280x720
    fly) echo "timelines/flythrough.yaml --frame 120 --width 640 --height 360" ;;
    cut) echo "examples/cut-open.yaml --width 640 --height 360" ;;
    mu20) echo "examples/default.yaml --width 640 --height 360 --set fractal.mu=[-1,0.2,0,0] --set fractal.max_iterations=20" ;;
    # the bench's "close-up 0.02 from the surface" (src/cli/bench_scenes.cpp)
    close) echo "examples/default.yaml --width 640 --height 360 --set fractal.mu=[-0.125,0.744,0,0] --set camera.position=[0,0,0.983,0]" ;;
    *) echo "unknown scene $1" >&2; exit 2 ;;
  esac
}
row=refined
# shellcheck source=scripts/study-driver.sh
source scripts/study-driver.sh "$@"
