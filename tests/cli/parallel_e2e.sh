#!/usr/bin/env bash
# examples/parallel.sh end to end on this machine: shards through GNU parallel, then encode;
# the frames must be bit-identical to a one-process run, and a re-run after deleting frames
# must render only those.
#   tests/cli/parallel_e2e.sh JULIA4D_BINARY SOURCE_DIR
set -euo pipefail
julia4d=$(realpath "$1")
src=$(realpath "$2")
if ! command -v parallel >/dev/null; then
  echo "SKIPPED: GNU parallel is not installed (scripts/install-deps.sh installs it)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAILED: $*"; exit 1; }
cat > "$tmp/par.yaml" <<TL
fps: 10
frames: 20
fractal: {mu: [-0.2, 0.8, 0, 0]}
image: {width: 80, height: 60}
tracks:
  mu.j:
    - {frame: 0, value: 0, interp: ease}
    - {frame: 19, value: 0.3}
TL
"$julia4d" animate "$tmp/par.yaml" --quiet -o "$tmp/ref/frame_%05d.png"
out=$(JULIA4D=$julia4d "$src/examples/parallel.sh" "$tmp/par.yaml" "$tmp/out" 3 -- --will-cite)
[[ $out == "$tmp/out/par.mp4" ]] || fail "parallel.sh printed $out"
for f in "$tmp"/ref/*.png; do cmp -s "$f" "$tmp/out/frames/$(basename "$f")" || fail "$(basename "$f") differs"; done
"$julia4d" probe "$tmp/out/par.mp4" | grep -q '^frames: 20$' || fail "video lacks frames"
# A lost frame: the same command again renders just that one.
rm "$tmp/out/frames/frame_00007.png" "$tmp/out/par.mp4"
JULIA4D=$julia4d "$src/examples/parallel.sh" "$tmp/par.yaml" "$tmp/out" 3 -- --will-cite >/dev/null
cmp -s "$tmp/ref/frame_00007.png" "$tmp/out/frames/frame_00007.png" || fail "frame 7 was not restored"
"$julia4d" probe "$tmp/out/par.mp4" | grep -q '^frames: 20$' || fail "video lacks frames after the re-run"
# encode refuses a gap and names it.
rm "$tmp/out/frames/frame_00011.png"
if msg=$("$julia4d" encode "$tmp/out/frames/frame_%05d.png" --timeline "$tmp/par.yaml" -q -o "$tmp/gap.mp4" 2>&1); then
  fail "encode accepted a sequence with a gap"
fi
[[ $msg == *"1 frame(s) missing between 0 and 19: 11"* ]] || fail "encode said: $msg"
rm "$tmp/out/frames/frame_00019.png"
msg=$("$julia4d" encode "$tmp/out/frames/frame_%05d.png" --timeline "$tmp/par.yaml" -q -o "$tmp/gap.mp4" 2>&1) || true
[[ $msg == *"2 frame(s) missing between 0 and 19: 11, 19"* ]] || fail "encode missed the last frame: $msg"
# Any file name: spaces, quotes, $(...) and a newline in the timeline's and the output's paths
# reach julia4d as they are, and no part of them runs as a command (GNU parallel's default is to
# hand the composed line to a shell).
hostile="$tmp/q \$(touch PWNED) \"d\" 'e' \`touch PWNED2\`"$'\n'"f; touch PWNED3"
mkdir -p "$hostile"
cp "$tmp/par.yaml" "$hostile/t \$(touch PWNED4).yaml"
out=$(cd "$tmp" && JULIA4D=$julia4d "$src/examples/parallel.sh" "$hostile/t \$(touch PWNED4).yaml" "$hostile/o 'u' t" 2 \
      -- --will-cite) || fail "parallel.sh failed on names with quotes, \$(...) and a newline"
[[ -z $(find "$tmp" -name 'PWNED*') ]] || fail "a file name ran as a command: $(find "$tmp" -name 'PWNED*')"
[[ $out == "$hostile/o 'u' t/t \$(touch PWNED4).mp4" ]] || fail "parallel.sh printed $out"
for f in "$tmp"/ref/*.png; do
  cmp -s "$f" "$hostile/o 'u' t/frames/$(basename "$f")" || fail "$(basename "$f") differs under the hostile name"
done
"$julia4d" probe "$out" | grep -q '^frames: 20$' || fail "the video under the hostile name lacks frames"
echo "1 passed, 0 failed"
