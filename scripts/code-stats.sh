#!/usr/bin/env bash
# Files, lines and comment share of source folders, for before/after notes on structure work:
#   scripts/code-stats.sh [DIR ...]        (default: every module under this checkout's src/)
# Per folder: files, lines, comment lines (lines whose first non-blank characters are // or
# that lie inside a /* */ block) as a share of the non-blank lines; then the five largest files
# of all the folders given, each with its own comment share.
set -euo pipefail
dirs=("$@")
if ((${#dirs[@]} == 0)); then
  cd "$(dirname "$0")/.."
  mapfile -t dirs < <(find src -mindepth 1 -maxdepth 1 -type d | sort)
fi
awk_share='
  FNR == 1 { if (name != "") emit(); name = FILENAME; lines = 0; blank = 0; comment = 0; inblock = 0 }
  { lines++ }
  /^[[:space:]]*$/ { blank++; next }
  inblock { comment++; if ($0 ~ /\*\//) inblock = 0; next }
  /^[[:space:]]*\/\// { comment++; next }
  /^[[:space:]]*\/\*/ { comment++; if ($0 !~ /\*\//) inblock = 1; next }
  function emit() { printf "%s %d %d %d\n", name, lines, blank, comment }
  END { if (name != "") emit() }'
printf '%-16s %6s %7s %8s\n' folder files lines comments
all=()
for d in "${dirs[@]}"; do
  mapfile -t fs < <(find "$d" -maxdepth 1 -type f \( -name '*.h' -o -name '*.cpp' \) | sort)
  ((${#fs[@]})) || continue
  all+=("${fs[@]}")
  awk "$awk_share" "${fs[@]}" | awk -v d="$d" '{ n++; l += $2; b += $3; c += $4 }
    END { printf "%-16s %6d %7d %7.1f%%\n", d, n, l, (l - b) ? 100 * c / (l - b) : 0 }'
done
echo "largest files:"
awk "$awk_share" "${all[@]}" | sort -k2,2nr | head -5 |
  awk '{ printf "  %-40s %5d lines, %4.1f%% comments\n", $1, $2, ($2 - $3) ? 100 * $4 / ($2 - $3) : 0 }'
