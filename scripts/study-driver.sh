# shellcheck shell=bash disable=SC2154  # scenes, dir, row and args() come from the caller
# The criterion studies' driver (sourced by scripts/refine-study.sh and scripts/blur-study.sh):
# `ref`, `run` and `perf` over $scenes, each scene's render options from the caller's args().
# The caller sets dir (the files' folder) and row: "refined" prints the samples a refined pixel
# takes, "pixel" the samples a pixel; $EXTRA adds render options to run and perf.
[ $# -lt 2 ] && { sed -n 2,15p "$0"; exit 2; }
mode=$1 bin=$2
case $mode in
  ref)
    for s in $scenes; do
      # shellcheck disable=SC2046
      nice "$bin" render $(args "$s") --set image.samples=64 --set image.adaptive=false -o "$dir/ref-$s.png" \
        --stats "$dir/ref-$s.json" --threads 0
    done ;;
  run)
    name=$3 envs=${4:-}
    for s in $scenes; do
      out=$dir/v-$name-$s
      # shellcheck disable=SC2046,SC2086
      env $envs nice "$bin" render $(args "$s") ${EXTRA:-} -o "$out.png" --stats "$out.json" --threads 0
      err=$(/usr/bin/python3 scripts/refine-error.py "$dir/ref-$s.png" "$out.png" | tail -1 | cut -f2-)
      /usr/bin/python3 - "$s" "$name" "$out.json" "$err" "$row" <<'PY'
import json, sys
s, n, f, err, row = sys.argv[1:]
j = json.load(open(f))
r, spp = j["refined_fraction"], j["samples_per_pixel"]
per = f"{(spp - 1) / r if r else 0:.2f}" if row == "refined" else f"{spp:.3f}"
print(f"{s}\t{n}\t{j['iterations']}\t{100 * r:.2f}\t{per}\t{err}")
PY
    done ;;
  perf)
    name=$3 envs=${4:-}
    for s in $scenes; do
      # shellcheck disable=SC2046,SC2086
      ms=$(env $envs perf stat -r 5 -e task-clock -x, "$bin" render $(args "$s") ${EXTRA:-} -o "$dir/perf.png" \
           --threads 1 2>&1 >/dev/null | grep task-clock | cut -d, -f1,4)
      echo -e "$s\t$name\t$ms"
    done ;;
  *) sed -n 2,15p "$0"; exit 2 ;;
esac
