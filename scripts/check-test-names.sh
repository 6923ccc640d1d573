#!/usr/bin/env bash
# Every Catch2 test name must survive catch_discover_tests: ctest runs each case as
# `julia4d_tests "NAME"`, so a name with ';' is split into several CMake list entries, and ','
# '[' ']' (test-spec syntax), a trailing '\', a leading '~' or a '*' at either end turn it into a
# spec that matches some other set of tests or none at all, and an empty run "passes".
#   scripts/check-test-names.sh path/to/julia4d_tests
set -uo pipefail
bin="${1:?usage: check-test-names.sh path/to/julia4d_tests}"
names="$("$bin" --list-test-names-only)" || { echo "check-test-names: $bin --list-test-names-only failed" >&2; exit 1; }
count=0 bad=0
while IFS= read -r name; do
  [[ -n "$name" ]] || continue
  count=$((count + 1))
  why=""
  case "$name" in
    *";"*) why="';' splits it into several ctest entries" ;;
    *","*) why="',' makes it two test specs" ;;
    *"["* | *"]"*) why="'[' or ']' is read as a tag" ;;
    *'\') why="a trailing '\\' escapes the list separator" ;;
    "~"*) why="a leading '~' negates the spec" ;;
    "*"* | *"*") why="a '*' at either end is a wildcard" ;;
  esac
  if [[ -n "$why" ]]; then
    echo "check-test-names: unsafe test name \"$name\": $why" >&2
    bad=$((bad + 1))
  fi
done <<<"$names"
if ((count == 0)); then echo "check-test-names: $bin lists no tests" >&2; exit 1; fi
if ((bad)); then echo "check-test-names: $bad of $count test names are unsafe for catch_discover_tests; rename them" >&2; exit 1; fi
echo "check-test-names: ok ($count test cases)"
