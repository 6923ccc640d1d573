#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time: scripts/fuzz.sh BUILD_DIR TARGET SECONDS [WORK_DIR]
# TARGET is scene, timeline, set, studio, audio or image. The corpus lives in
# WORK_DIR/corpus-TARGET (default BUILD_DIR/fuzz-work), seeded from examples/*.yaml and
# timelines/*.yaml (or fuzz/seeds-TARGET for the others: requests, sound files, images) on every
# run, so the seeds are never duplicated in git. Crash, timeout and OOM
# reproducers are kept in WORK_DIR/artifacts-TARGET/; any of them fails the run (exit 1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$1" target="$2" seconds="$3"
work="${4:-$build/fuzz-work}"
bin="$build/fuzz_$target"
[[ -x "$bin" ]] || { echo "fuzz.sh: no $bin (configure with -DJULIA4D_FUZZ=ON)" >&2; exit 2; }
corpus="$work/corpus-$target" artifacts="$work/artifacts-$target"
mkdir -p "$corpus" "$artifacts"
case "$target" in
  scene) cp "$root"/examples/*.yaml "$corpus"/ ;;
  timeline) cp "$root"/timelines/*.yaml "$root"/examples/*.yaml "$corpus"/ ;;
  set|studio|audio|image) cp "$root"/fuzz/seeds-"$target"/* "$corpus"/ ;;
  *) echo "fuzz.sh: unknown target $target (scene, timeline, set, studio, audio, image)" >&2; exit 2 ;;
esac
# The YAML dictionary for YAML inputs, the HTTP one for requests; binary formats go without.
dict=()
case "$target" in
  scene|timeline|set) dict=(-dict="$root/fuzz/yaml.dict") ;;
  studio) dict=(-dict="$root/fuzz/http.dict") ;;
esac
# -timeout: one input may take at most 10 s (J4D_FUZZ_TIMEOUT: more for a long run at low
# priority on a busy machine, where a starved process overruns it without being slow); -rss_limit_mb bounds memory; leak detection stays
# on (ASan's default in the fuzzer), and UBSan is fatal (-fno-sanitize-recover at build time).
# scripts/lsan.supp: the third-party leaks the ASan stage also ignores (OpenImageIO keeps a failed
# read's message in per-thread storage: fuzz_image meets it on every damaged image).
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
status=0
"$bin" "$corpus" "${dict[@]}" -max_total_time="$seconds" -max_len=8192 \
  -timeout="${J4D_FUZZ_TIMEOUT:-10}" -report_slow_units="${J4D_FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
  >"$work/log-$target.txt" 2>&1 || status=$?
tail -n 25 "$work/log-$target.txt"
found=$(find "$artifacts" -type f | wc -l)
echo "fuzz_$target: ${seconds}s, exit $status, corpus $(find "$corpus" -type f | wc -l) files, $found artifacts in $artifacts"
if ((status != 0 || found != 0)); then exit 1; fi
