#!/usr/bin/env bash
# The module walls of ../shared/style.md (sections 3, 4 and 6), checked on the sources:
#   scripts/check-layering.sh [SRC_DIR]      (default: src/ of this checkout)
# 1. Third-party walls: src/{core,math,scene,fractal,render} include no yaml-cpp, OpenImageIO or
#    libav*/libsw*; yaml-cpp (include or YAML::) only in src/timeline/yaml_*; OpenImageIO only
#    in src/io/image_oiio* (the module libjulia4d_oiio.so); libav*/libsw* (include, AV* types,
#    av_/sws_ calls) only in src/io/av_* (the module libjulia4d_av.so). The executables never
#    link either library: they load the modules on first use (src/io/modules.h). cpp-httplib
#    (include or httplib::) only in src/studio/http_* (the module libjulia4d_studio.so). libpng
#    (include, png_ calls) only in src/io/png_* (PNG is written in the executable). OpenVDB
#    (include or openvdb::) only in src/io/vdb_* (the module libjulia4d_vdb.so).
# 2. The internal module DAG: core <- math <- scene <- fractal <- render; timeline -> scene;
#    io -> core; pipeline -> {render, timeline, io}; studio -> pipeline; cli -> all; python (the
#    Python module) -> all. A module may
#    include its own headers and those of any module it reaches along the arrows (so scene never
#    includes render). A directory under src/ that is not in the table below is an error too, so
#    a new module gets its rule when it is added.
# 3. Inside render: the renderer's private headers (render/depth_pass.h, refiner.h, render_stats.h,
#    pixel_passes.h) are included only by src/render files; the per-target kernel parts
#    (render/*-inl.h, which have no include guard and expect a Highway target namespace) only by a
#    file compiled per instruction set (one that includes hwy/foreach_target.h).
# Prints every violation as file:line: message and exits 1 if there is any.
set -uo pipefail
src="${1:-$(cd "$(dirname "$0")/.." && pwd)/src}"
[[ -d "$src" ]] || { echo "check-layering: no directory $src" >&2; exit 2; }
cd "$src/.." && src="$(basename "$src")"  # messages name src/module/file.cpp

# Each module and the modules it may include (the transitive closure of the arrows).
declare -A allowed=(
  [core]="core"
  [math]="math core"
  [scene]="scene math core"
  [fractal]="fractal scene math core"
  [render]="render fractal scene math core"
  [timeline]="timeline scene math core"
  [io]="io core"
  [pipeline]="pipeline render fractal timeline scene math core io"
  [studio]="studio pipeline render fractal timeline scene math core io"
  [cli]="cli studio pipeline render fractal timeline scene math core io"
  [python]="python cli studio pipeline render fractal timeline scene math core io"
)

fail=0
violation() { echo "$1: $2"; fail=1; }

# Lines of code in FILES that match the extended regex, as file:line:text, comments skipped.
matches() {
  local re="$1"; shift
  (($#)) || return 0
  grep -HnE "$re" "$@" 2>/dev/null | grep -vE '^[^:]+:[0-9]+:[[:space:]]*//' || true
}

mapfile -t files < <(find "$src" -type f \( -name '*.h' -o -name '*.cpp' -o -name '*.hpp' -o -name '*.inl' \) | sort)

# Unknown modules.
for d in "$src"/*/; do
  m="$(basename "$d")"
  [[ -n "${allowed[$m]+x}" ]] || violation "${d%/}" "unknown module '$m': give it a rule in scripts/check-layering.sh"
done

# 1. Third-party walls.
yaml_re='#[[:space:]]*include[[:space:]]*[<"]yaml-cpp/|YAML::'
oiio_re='#[[:space:]]*include[[:space:]]*[<"]OpenImageIO/|\bOIIO(::|_[A-Z])|\bOIIO\b'
http_re='#[[:space:]]*include[[:space:]]*[<"]httplib\.h[>"]|\bhttplib::'
png_re='#[[:space:]]*include[[:space:]]*[<"](lib)?png\.h[>"]|\bpng_[A-Za-z0-9_]+[[:space:]]*\('
av_re='#[[:space:]]*include[[:space:]]*[<"]lib(av[a-z]*|sw[a-z]*)/|\bAV[A-Z][A-Za-z]+\b|\b(av|avcodec|avformat|avio|sws|swr)_[a-z_]+[[:space:]]*\('
vdb_re='#[[:space:]]*include[[:space:]]*[<"]openvdb/|\bopenvdb::'
for f in "${files[@]}"; do
  rel="${f#"$src"/}"
  m="${rel%%/*}" base="${rel#*/}"
  case "$m" in core | math | scene | fractal | render) core=1 ;; *) core=0 ;; esac
  if [[ ! ( $m == timeline && $base == yaml_* ) ]]; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" \
        "yaml-cpp outside src/timeline/yaml_*$([[ $core == 1 ]] && echo ' (the render core never sees it)')"
    done < <(matches "$yaml_re" "$f")
  fi
  if [[ ! ( $m == io && $base == image_oiio* ) ]]; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" "OpenImageIO outside src/io/image_oiio* (the image module)"
    done < <(matches "$oiio_re" "$f")
  fi
  if [[ ! ( $m == studio && $base == http_* ) ]]; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" "cpp-httplib outside src/studio/http_* (the studio module)"
    done < <(matches "$http_re" "$f")
  fi
  if [[ ! ( $m == io && $base == png_* ) ]]; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" "libpng outside src/io/png_* (the PNG writer)"
    done < <(matches "$png_re" "$f")
  fi
  if [[ ! ( $m == io && $base == av_* ) ]]; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" "libav outside src/io/av_* (the video module)"
    done < <(matches "$av_re" "$f")
  fi
  if [[ ! ( $m == io && $base == vdb_* ) ]]; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" "OpenVDB outside src/io/vdb_* (the volume module)"
    done < <(matches "$vdb_re" "$f")
  fi
done

# 2. The internal DAG: every #include "module/..." of a project header.
for f in "${files[@]}"; do
  rel="${f#"$src"/}"
  m="${rel%%/*}"
  [[ -n "${allowed[$m]+x}" ]] || continue
  while IFS= read -r hit; do
    [[ -n "$hit" ]] || continue
    line="$(cut -d: -f2 <<<"$hit")"
    inc="$(sed -E 's/.*#[[:space:]]*include[[:space:]]*"([^"]*)".*/\1/' <<<"$hit")"
    [[ "$inc" == */* ]] || continue  # a header beside this file
    target="${inc%%/*}"
    [[ -d "$src/$target" ]] || continue  # not one of ours (e.g. a third-party "x/y.h")
    [[ " ${allowed[$m]} " == *" $target "* ]] ||
      violation "$f:$line" "module '$m' includes \"$inc\": $m may include only ${allowed[$m]// /, } (../shared/style.md section 6)"
  done < <(matches '#[[:space:]]*include[[:space:]]*"[^"]+"' "$f")
done

# 3. The render module's private headers and per-target parts.
private_re='#[[:space:]]*include[[:space:]]*"render/(depth_pass|refiner|render_stats|pixel_passes)\.h"'
inl_re='#[[:space:]]*include[[:space:]]*"render/[A-Za-z0-9_]+-inl\.h"'
for f in "${files[@]}"; do
  rel="${f#"$src"/}"
  m="${rel%%/*}"
  if [[ $m != render ]]; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" "a render-private header outside src/render"
    done < <(matches "$private_re" "$f")
  fi
  if ! grep -qE '#[[:space:]]*include[[:space:]]*<hwy/foreach_target\.h>' "$f"; then
    while IFS= read -r hit; do
      [[ -n "$hit" ]] && violation "${hit%%:*}:$(cut -d: -f2 <<<"$hit")" \
        "a per-target render/*-inl.h outside a Highway per-target file (hwy/foreach_target.h)"
    done < <(matches "$inl_re" "$f")
  fi
done

if ((fail)); then
  echo "check-layering: violations above" >&2
  exit 1
fi
echo "check-layering: ok (${#files[@]} files)"
