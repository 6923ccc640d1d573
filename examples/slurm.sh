#!/usr/bin/env bash
# Renders a julia4d timeline on a SLURM cluster: a job array of shards, then a dependent job
# that encodes the frames into a video.
#
#   examples/slurm.sh TIMELINE OUTDIR [SHARDS] [--tasks LIST] [-- SBATCH-OPTIONS...]
#
#   TIMELINE  the timeline file (a path every node can read)
#   OUTDIR    shared folder for frames/ and the video (OUTDIR/NAME.mp4)
#   SHARDS    number of array tasks (default 8); task I renders the frames f with f mod SHARDS = I
#   --tasks   only these array tasks, e.g. "3" or "1,5-6": re-run failed shards; with --resume
#             (always on) a task renders only the frames it is missing
#
# Environment: JULIA4D (default: julia4d on PATH), JULIA4D_THREADS (threads per task, default
# SLURM's CPUs per task), ENCODE_ARGS (extra options for julia4d encode, e.g. "--crf 16").
# Assumes only shared storage: OUTDIR (and TIMELINE) must be the same path on every node.
# Prints the array job id and the encode job id, one per line. Any file name is safe: the paths
# go into the job scripts quoted with printf %q (OUTDIR may not hold a %, which sbatch's --output
# and the frame pattern read as their own).
set -euo pipefail

usage() { sed -n '2,17p' "$0" >&2; exit 2; }
[[ $# -ge 2 ]] || usage
timeline=$(realpath "$1")
outdir=$(realpath -m "$2")
shift 2
shards=8
if [[ $# -gt 0 && $1 =~ ^[0-9]+$ ]]; then shards=$1; shift; fi
tasks="0-$((shards - 1))"
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --tasks) tasks=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) usage ;;
  esac
done
julia4d=$(command -v "${JULIA4D:-julia4d}") || { echo "slurm.sh: julia4d not found (set JULIA4D)" >&2; exit 2; }
"$julia4d" validate "$timeline" >/dev/null
[[ $outdir != *%* ]] || { echo "slurm.sh: OUTDIR may not hold a %" >&2; exit 2; }
name=$(basename "${timeline%.*}")
jobname=$(printf '%s' "$name" | tr -c 'A-Za-z0-9._-' '_')  # a job name is shown, not run: plain characters
mkdir -p "$outdir/frames" "$outdir/logs"
# Each path as one shell word for the job scripts (printf %q: quotes, $, newlines kept literal).
q_julia4d=$(printf %q "$julia4d")
q_timeline=$(printf %q "$timeline")
q_frames=$(printf %q "$outdir/frames/frame_%05d.png")
q_stats=$(printf %q "$outdir/logs/render_")
q_video=$(printf %q "$outdir/$name.mp4")

# The shard count is fixed here, not taken from SLURM_ARRAY_TASK_COUNT, so that re-running a
# single task (--tasks 3) still renders shard 3 of the original split.
array=$(sbatch --parsable --job-name="j4d-$jobname" --array="$tasks" "${extra[@]}" \
  --output="$outdir/logs/render_%a.log" <<JOB
#!/usr/bin/env bash
set -euo pipefail
threads=\${JULIA4D_THREADS:-\${SLURM_CPUS_PER_TASK:-0}}
exec $q_julia4d animate $q_timeline --shard "\$SLURM_ARRAY_TASK_ID/$shards" --resume --quiet \
  --threads "\$threads" -o $q_frames --stats $q_stats"\$SLURM_ARRAY_TASK_ID.json"
JOB
)
array=${array%%;*}
encode=$(sbatch --parsable --job-name="j4d-$jobname-encode" --dependency="afterok:$array" "${extra[@]}" \
  --output="$outdir/logs/encode.log" <<JOB
#!/usr/bin/env bash
set -euo pipefail
exec $q_julia4d encode $q_frames --timeline $q_timeline --quiet ${ENCODE_ARGS:-} \
  -o $q_video
JOB
)
echo "${array}"
echo "${encode%%;*}"
