#!/usr/bin/env bash
# Times julia4d's studio and paper looks against Mandelbulber2 (shadows + AO) on the same set,
# 1280x720, side by side in one run; whole processes, wall clock, best of N runs each.
#   scripts/compare-mandelbulber.sh [build/julia4d] [runs]
# Mandelbulber2 2.20 is the Debian package `mandelbulber2`; its settings file is the peer's
# (/work/shared/reference/mandelbulber2-julia.fract, or $FRACT).
set -euo pipefail
J4D=${1:-build/julia4d}
RUNS=${2:-3}
if [[ ! -f $J4D || ! -x $J4D ]]; then
  echo "compare-mandelbulber.sh: $J4D is not the julia4d executable (e.g. build/julia4d)" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")/.." && pwd)
FRACT=${FRACT:-$here/../../shared/reference/mandelbulber2-julia.fract}
[[ -f $FRACT ]] || FRACT=/work/shared/reference/mandelbulber2-julia.fract
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

best() {  # best wall time of RUNS runs of the command, in seconds
  local b=
  for _ in $(seq "$RUNS"); do
    local s e
    s=$(date +%s.%N)
    if ! "$@" >/dev/null 2>"$out/err"; then  # a failed run is no time: say so and stop
      echo "compare-mandelbulber.sh: failed: $* : $(tail -n 1 "$out/err")" >&2
      exit 1
    fi
    e=$(date +%s.%N)
    b=$(echo "$e - $s" | bc -l | awk -v b="$b" '{ if (b == "" || $1 < b) print $1; else print b }')
  done
  echo "$b"
}

scene="$here/examples/default.yaml"
# The defaults (studio look, adaptive antialiasing up to 16 samples), then one sample a pixel.
studio=$(best "$J4D" render "$scene" -o "$out/studio.png")
paper=$(best "$J4D" render "$scene" --set shading.preset=paper -o "$out/paper.png")
studio1=$(best "$J4D" render "$scene" --set image.samples=1 -o "$out/studio1.png")
paper1=$(best "$J4D" render "$scene" --set shading.preset=paper --set image.samples=1 -o "$out/paper1.png")
printf 'julia4d studio          1280x720  %.3f s\n' "$studio"
printf 'julia4d paper           1280x720  %.3f s   (studio / paper = %.2f)\n' "$paper" "$(echo "$studio / $paper" | bc -l)"
printf 'julia4d studio, 1 spp   1280x720  %.3f s\n' "$studio1"
printf 'julia4d paper, 1 spp    1280x720  %.3f s   (studio / paper = %.2f)\n' "$paper1" "$(echo "$studio1 / $paper1" | bc -l)"
if command -v mandelbulber2 >/dev/null; then
  mb=$(best mandelbulber2 --nogui --format png -r 1280x720 -O ambient_occlusion_enabled=true \
    -O shadows_enabled=true -o "$out/mb.png" "$FRACT")
  printf 'mandelbulber2           1280x720  %.3f s   (mandelbulber2 / studio = %.1f, / studio 1 spp = %.1f)\n' \
    "$mb" "$(echo "$mb / $studio" | bc -l)" "$(echo "$mb / $studio1" | bc -l)"
else
  echo "mandelbulber2 is not installed (apt-get install mandelbulber2)"
fi
