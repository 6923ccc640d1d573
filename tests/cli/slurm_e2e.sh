#!/usr/bin/env bash
# End-to-end render farm test on a real single-node SLURM cluster (slurmctld, slurmd, munge),
# bound to 127.0.0.1, with every file under a temporary folder. It renders a small timeline
# through examples/slurm.sh (a job array plus a dependent encode job), checks the video and that
# the frames are bit-identical to a one-process run, then cancels one array task part-way,
# re-runs only that task with --resume, and checks again.
#
#   tests/cli/slurm_e2e.sh JULIA4D_BINARY SOURCE_DIR
#
# Exit 77 (ctest: skipped) when the SLURM or munge programs are missing; .ci/run installs them.
set -euo pipefail
julia4d=$(realpath "$1")
src=$(realpath "$2")
for prog in slurmctld slurmd sbatch squeue scontrol scancel munged mungekey; do
  if ! command -v "$prog" >/dev/null; then
    echo "SKIPPED: $prog is not installed, so the SLURM end-to-end test cannot run (scripts/install-deps.sh installs it)"
    exit 77
  fi
done
start=$EPOCHREALTIME
tmp=$(mktemp -d /tmp/julia4d-slurm-XXXXXX)
chmod 0755 "$tmp"  # munged insists that everyone may traverse the path to its socket
pids=()
cleanup() {
  local rc=$?
  # Jobs first (a running step outlives slurmd), then the daemons, by PID.
  if [[ -n ${SLURM_CONF:-} ]]; then timeout 10 scancel --quiet --full --name=j4d-farm 2>/dev/null || true; fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [[ $rc -ne 0 ]]; then
    echo "--- logs ($tmp) ---"
    tail -n 20 "$tmp"/log/* "$tmp"/out/logs/* 2>/dev/null || true
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }
note() { awk -v a="$start" -v b="$EPOCHREALTIME" -v m="$*" 'BEGIN { printf "[%5.1fs] %s\n", b - a, m }'; }

# A free pair of TCP ports on the loopback interface.
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
for _ in $(seq 50); do
  port=$((20000 + RANDOM % 20000))
  port_free "$port" && port_free $((port + 1)) && break
done
mkdir -p "$tmp"/{munge,state,spool,log}
chmod 0755 "$tmp/munge"
mungekey --create --keyfile="$tmp/munge.key" >/dev/null 2>&1 || mungekey -c -k "$tmp/munge.key"
munged --key-file="$tmp/munge.key" --socket="$tmp/munge/munge.sock" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed" --foreground >/dev/null 2>&1 &
pids+=($!)
host=$(hostname -s)
cat > "$tmp/slurm.conf" <<CONF
ClusterName=j4dtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MailProg=/bin/true
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SchedulerParameters=batch_sched_delay=0
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=j4d Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
for _ in $(seq 50); do [[ -S $tmp/munge/munge.sock ]] && break; sleep 0.1; done
[[ -S $tmp/munge/munge.sock ]] || fail "munged did not start"
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 100); do
  if timeout 5 sinfo -h -o %t 2>/dev/null | grep -q idle; then up=1; break; fi
  sleep 0.1
done
[[ $up == 1 ]] || fail "the SLURM node did not come up"
note "cluster up (slurmctld port $port, 127.0.0.1 only)"

# Waits for jobs to leave the queue (bounded) and requires each to have COMPLETED with 0:0.
wait_jobs() {
  local deadline=$(( $(date +%s) + 90 ))
  while :; do
    local q
    q=$(timeout 10 squeue -h -o %i -j "$(IFS=,; echo "$*")" 2>/dev/null) || fail "squeue failed: is slurmctld alive?"
    [[ -z $q ]] && break
    [[ $(date +%s) -lt $deadline ]] || fail "jobs $* still queued after 90 s"
    sleep 0.2
  done
}
job_states() { scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr '\n' ' '; }
require_completed() {
  local info
  info=$(scontrol -o show job "$1")
  if echo "$info" | grep -o 'JobState=[A-Z_]*' | grep -qv COMPLETED; then fail "job $1: $(job_states "$1")"; fi
  if echo "$info" | grep -o ' ExitCode=[0-9:]*' | grep -qv ' ExitCode=0:0'; then fail "job $1 exit codes: $(echo "$info" | grep -o ' ExitCode=[0-9:]*' | tr '\n' ' ')"; fi
}

# A small timeline: 36 frames of a turning camera, slow enough per frame (a plain post-step
# scan) that a task can be caught part-way.
cat > "$tmp/farm.yaml" <<TL
fps: 12
frames: 36
fractal: {mu: [-0.2, 0.8, 0, 0]}
march: {method: poststep, z_resolution: 600}
image: {width: 240, height: 180}
tracks:
  camera.rotate.xz:
    - {frame: 0, value: 0, interp: linear}
    - {frame: 36, value: 90}
TL
"$julia4d" animate "$tmp/farm.yaml" --quiet -o "$tmp/ref/frame_%05d.png"
note "reference: 36 frames in one process"

check_result() {
  local out=$1
  for f in "$tmp"/ref/frame_*.png; do
    cmp -s "$f" "$out/frames/$(basename "$f")" || fail "$(basename "$f") differs from the one-process run"
  done
  local probe
  probe=$("$julia4d" probe "$out/farm.mp4")
  echo "$probe" | grep -q '^frames: 36$' || fail "video has the wrong frame count: $probe"
  echo "$probe" | grep -q '^fps: 12/1$' || fail "video has the wrong rate: $probe"
}

# 1. The whole animation as a 4-task array plus the encode job.
mapfile -t ids < <(JULIA4D=$julia4d JULIA4D_THREADS=1 "$src/examples/slurm.sh" "$tmp/farm.yaml" "$tmp/out" 4 -- --job-name=j4d-farm)
[[ ${#ids[@]} == 2 ]] || fail "slurm.sh printed ${ids[*]}"
wait_jobs "${ids[@]}"
require_completed "${ids[0]}"
require_completed "${ids[1]}"
check_result "$tmp/out"
note "array job ${ids[0]} and encode job ${ids[1]}: video of 36 frames, frames bit-identical"

# 2. Cancel one array task part-way, re-run only it with --resume.
rm -rf "$tmp/out2"
mapfile -t ids < <(JULIA4D=$julia4d JULIA4D_THREADS=1 "$src/examples/slurm.sh" "$tmp/farm.yaml" "$tmp/out2" 2 -- --job-name=j4d-farm)
array=${ids[0]}
# Wait until task 1 has written a few of its 18 frames (odd numbers), then cancel it.
for _ in $(seq 400); do
  n=$(ls "$tmp/out2/frames" 2>/dev/null | grep -cE 'frame_[0-9]*[13579]\.png' || true)
  [[ $n -ge 2 ]] && break
  sleep 0.02
done
scancel "${array}_1"
for _ in $(seq 100); do squeue -h -j "${array}_1" 2>/dev/null | grep -q . || break; sleep 0.1; done
before=$(ls "$tmp/out2/frames" | grep -cE 'frame_[0-9]*[13579]\.png' || true)
state=$(scontrol -o show job "${array}_1" | grep -o 'JobState=[A-Z_]*')
note "cancelled task ${array}_1 ($state) with $before of its 18 frames on disk"
[[ $state == JobState=CANCELLED ]] || [[ $before -lt 18 ]] || fail "task 1 finished before it could be cancelled ($state)"
# The encode job waits on afterok, which can no longer be met: it must not have produced a video.
scancel "${ids[1]}" 2>/dev/null || true
wait_jobs "$array" "${ids[1]}"
[[ ! -e $tmp/out2/farm.mp4 ]] || fail "a video appeared although a task was cancelled"
mapfile -t ids < <(JULIA4D=$julia4d JULIA4D_THREADS=1 "$src/examples/slurm.sh" "$tmp/farm.yaml" "$tmp/out2" 2 --tasks 1 -- --job-name=j4d-farm)
wait_jobs "${ids[@]}"
require_completed "${ids[0]}"
require_completed "${ids[1]}"
stats=$(cat "$tmp/out2/logs/render_1.json")
rendered=$(echo "$stats" | grep -o '"rendered": [0-9]*' | grep -o '[0-9]*$')
resumed=$(echo "$stats" | grep -o '"resumed": [0-9]*' | grep -o '[0-9]*$')
[[ $((rendered + resumed)) == 18 ]] || fail "resumed task covered $rendered + $resumed frames, not 18"
[[ $resumed == "$before" ]] || fail "resumed task skipped $resumed frames but $before were on disk"
check_result "$tmp/out2"
note "re-ran task 1 with --resume: rendered $rendered, kept $resumed; video of 36 frames, frames bit-identical"

# 3. Any file name: spaces, quotes, $(...), backquotes and a newline in the timeline's and the
# output folder's paths reach julia4d as they are, and no part of them runs in the job scripts.
hostile="$tmp/q \$(touch PWNED) \"d\" 'e' \`touch PWNED2\`"$'\n'"f; touch PWNED3"
mkdir -p "$hostile"
cat > "$hostile/t \$(touch PWNED4).yaml" <<TL
fps: 12
frames: 6
fractal: {mu: [-0.2, 0.8, 0, 0]}
image: {width: 64, height: 48}
TL
"$julia4d" animate "$hostile/t \$(touch PWNED4).yaml" --quiet -o "$tmp/ref3/frame_%05d.png"
mapfile -t ids < <(cd "$tmp" && JULIA4D=$julia4d JULIA4D_THREADS=1 "$src/examples/slurm.sh" \
                   "$hostile/t \$(touch PWNED4).yaml" "$hostile/o 'u' t" 2 -- --job-name=j4d-farm)
[[ ${#ids[@]} == 2 ]] || fail "slurm.sh printed ${ids[*]} for the hostile names"
wait_jobs "${ids[@]}"
require_completed "${ids[0]}"
require_completed "${ids[1]}"
[[ -z $(find "$tmp" -name 'PWNED*') ]] || fail "a file name ran as a command: $(find "$tmp" -name 'PWNED*')"
for f in "$tmp"/ref3/frame_*.png; do
  cmp -s "$f" "$hostile/o 'u' t/frames/$(basename "$f")" || fail "$(basename "$f") differs under the hostile name"
done
"$julia4d" probe "$hostile/o 'u' t/t \$(touch PWNED4).mp4" | grep -q '^frames: 6$' || fail "no whole video under the hostile name"
note "names with quotes, \$(...), backquotes and a newline: both jobs completed, nothing ran"
echo "1 passed, 0 failed"
