#!/usr/bin/env bash
# Renders a julia4d timeline in parallel shards with GNU parallel, then encodes the video.
#
#   examples/parallel.sh TIMELINE OUTDIR [SHARDS] [-- PARALLEL-OPTIONS...]
#
# On one machine: SHARDS processes at once (default: the number of cores, one thread each).
# Across machines: pass GNU parallel's --sshlogin list and give OUTDIR on shared storage, e.g.
#   examples/parallel.sh timelines/w-sweep.yaml /shared/ws 16 -- --sshlogin 8/node1,8/node2
# (each node needs julia4d on its PATH, or set JULIA4D to a path valid everywhere).
# Every shard runs with --resume, so running the same command again after a failure renders
# only the frames that are missing. The encode step refuses a sequence with a gap.
# Any file name is safe: parallel -q passes each argument as it is (no shell sees the paths).
set -euo pipefail
[[ $# -ge 2 ]] || { sed -n '2,12p' "$0" >&2; exit 2; }
timeline=$(realpath "$1")
outdir=$(realpath -m "$2")
shift 2
shards=$(nproc)
if [[ $# -gt 0 && $1 =~ ^[0-9]+$ ]]; then shards=$1; shift; fi
[[ ${1:-} == -- ]] && shift
julia4d=${JULIA4D:-julia4d}
command -v parallel >/dev/null || { echo "parallel.sh: GNU parallel is not installed" >&2; exit 2; }
"$julia4d" validate "$timeline" >/dev/null
[[ $outdir != *%* ]] || { echo "parallel.sh: OUTDIR may not hold a % (the frames are named OUTDIR/frames/frame_%05d.png)" >&2; exit 2; }
name=$(basename "${timeline%.*}")
mkdir -p "$outdir/frames"
seq 0 $((shards - 1)) | parallel -q --halt now,fail=1 "$@" \
  "$julia4d" animate "$timeline" --shard {}/"$shards" --resume --quiet --threads 1 \
  -o "$outdir/frames/frame_%05d.png"
"$julia4d" encode "$outdir/frames/frame_%05d.png" --timeline "$timeline" --quiet -o "$outdir/$name.mp4"
echo "$outdir/$name.mp4"
