#!/usr/bin/env bash
# Same behaviour, proven: renders the same work with two julia4d binaries and compares the outputs
# file by file.
#   scripts/compare-builds.sh OLD_BINARY NEW_BINARY [WORK_DIR]
# Each binary is run from its own folder (its modules libjulia4d_*.so load from there). The work:
# - every examples/*.yaml at --preview, as PNG and as EXR with all passes (RGBA, Z depth, N, P and
#   the shading passes), with the --stats JSON (iteration, sample and hit counts);
# - every timelines/*.yaml at --preview, its first, middle and last frames as EXR with all passes,
#   the middle one as PNG too;
# - a couple at full settings: two examples and one timeline frame (with its motion blur) as EXR
#   with all passes and --stats;
# - the --pixel march trace (depth, iterations, hit point) of a few pixels of every example.
# WORK_DIR (default: a new temporary folder) keeps the old binary's outputs for the next run.
# JSON keys that hold seconds (timings) are left out of the comparison; everything else must match
# byte for byte. Prints identical/DIFFERENT per file and exits 1 on any difference (2 on misuse).
set -uo pipefail
if (($# < 2)); then
    echo "usage: $0 OLD_BINARY NEW_BINARY [WORK_DIR]" >&2
    exit 2
fi
old="$(realpath "$1")" new="$(realpath "$2")"
for b in "$old" "$new"; do [[ -x "$b" ]] || { echo "compare-builds: $b is not an executable" >&2; exit 2; }; done
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="${3:-$(mktemp -d /tmp/compare-builds.XXXXXX)}"
mkdir -p "$work"
threads="${J4D_COMPARE_THREADS:-0}"

# run BINARY OUTDIR: renders the whole set with BINARY into OUTDIR.
run() {
    local bin="$1" out="$2" f name n mid last
    rm -rf "$out" && mkdir -p "$out"
    for f in "$repo"/examples/*.yaml; do
        name="$(basename "$f" .yaml)"
        "$bin" animate "$f" -o "$out/ex-$name-preview-%05d.png" --preview -q --threads "$threads" \
            --stats "$out/ex-$name-preview-png.json" || echo "render failed: $name" > "$out/ex-$name.failed"
        "$bin" animate "$f" -o "$out/ex-$name-preview-%05d.exr" --passes all --preview -q --threads "$threads" \
            --stats "$out/ex-$name-preview-exr.json" || echo "render failed: $name" > "$out/ex-$name.failed"
        # The march of single pixels (depth, iterations, the hit point), at the example's own size.
        local px
        for px in 80,60 160,120 320,240; do
            "$bin" render "$f" -o "$out/unused.png" --pixel "$px" > "$out/ex-$name-pixel-${px/,/-}.txt" 2>&1
        done
    done
    for f in "$repo"/timelines/*.yaml; do
        name="$(basename "$f" .yaml)"
        n="$("$bin" validate "$f" | sed -nE 's/.* ([0-9]+) frames at .*/\1/p')"
        [[ -n "$n" ]] || { echo "validate failed: $name" > "$out/tl-$name.failed"; continue; }
        mid=$((n / 2)) last=$((n - 1))
        local fr
        for fr in 0 "$mid" "$last"; do
            "$bin" animate "$f" -o "$out/tl-$name-preview-%05d.exr" --frames "$fr-$fr" --passes all --preview -q \
                --threads "$threads" --stats "$out/tl-$name-$fr-exr.json" --no-audio ||
                echo "render failed" > "$out/tl-$name-$fr.failed"
        done
        # The 8-bit PNG of the middle frame (the EXR frames hold the same RGBA in float).
        "$bin" animate "$f" -o "$out/tl-$name-preview-%05d.png" --frames "$mid-$mid" --preview -q \
            --threads "$threads" --stats "$out/tl-$name-$mid-png.json" --no-audio ||
            echo "render failed" > "$out/tl-$name-$mid-png.failed"
    done
    # Full settings: the scene's own size and z-resolution.
    for f in examples/fig1.yaml examples/cut-octant.yaml; do
        name="$(basename "$f" .yaml)"
        "$bin" render "$repo/$f" -o "$out/full-$name.exr" --passes all --threads "$threads" \
            --stats "$out/full-$name.json" > /dev/null 2>&1 || echo "render failed" > "$out/full-$name.failed"
    done
    "$bin" render "$repo/timelines/flyby.yaml" --frame 90 -o "$out/full-flyby-90.exr" --passes all \
        --threads "$threads" --stats "$out/full-flyby-90.json" > /dev/null 2>&1 ||
        echo "render failed" > "$out/full-flyby-90.failed"
    rm -f "$out/unused.png"
    # Timings differ from run to run: drop every key that holds seconds.
    local j
    for j in "$out"/*.json; do
        python3 - "$j" <<'EOF'
import json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if "seconds" not in k}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
p = sys.argv[1]
with open(p) as f:
    d = json.load(f)
with open(p, "w") as f:
    json.dump(strip(d), f, indent=1, sort_keys=True)
EOF
    done
}

# The old binary's outputs are kept in WORK_DIR and reused while the binary, its modules and the
# inputs are the same (a stamp of their checksums), so a second comparison renders only the new.
stamp() { cat "$1" "$(dirname "$1")"/libjulia4d_*.so "$repo"/examples/*.yaml "$repo"/timelines/*.yaml "$0" 2>/dev/null | sha256sum; }
start=$SECONDS
if [[ -f "$work/old/.stamp" && "$(cat "$work/old/.stamp")" == "$(stamp "$old")" ]]; then
    echo "compare-builds: old $old (outputs kept in $work/old)"
else
    echo "compare-builds: old $old"
    run "$old" "$work/old"
    stamp "$old" > "$work/old/.stamp"
fi
echo "compare-builds: new $new"
run "$new" "$work/new"

same=0 diff=0
while IFS= read -r name; do
    a="$work/old/$name" b="$work/new/$name"
    if [[ -f "$a" && -f "$b" ]] && cmp -s "$a" "$b"; then
        echo "identical  $name"
        same=$((same + 1))
    else
        [[ -f "$a" ]] || echo "DIFFERENT  $name (only in new)"
        [[ -f "$b" ]] || echo "DIFFERENT  $name (only in old)"
        [[ -f "$a" && -f "$b" ]] && echo "DIFFERENT  $name"
        diff=$((diff + 1))
    fi
done < <( (cd "$work/old" && ls; cd "$work/new" && ls) | sort -u)

echo "compare-builds: $same identical, $diff different ($((SECONDS - start)) s; outputs in $work)"
((diff == 0))
