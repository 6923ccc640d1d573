#!/usr/bin/env bash
# Every Catch2 test name must survive catch_discover_tests: CatchAddTests.cmake splits the
# listing into a CMake list and runs each case as `julia4d_tests "NAME"`, so a name with ';'
# becomes several ctest entries that match nothing and "pass"; a trailing '\' escapes the
# separator; a leading '-' is read as an option; a leading '~' negates the spec and a '*' at
# either end is a wildcard. ',' '[' and ']' are test-spec syntax too; Catch2 2.13's
# CatchAddTests.cmake escapes them (so today's names with commas do run), but a bracket also
# reads as a tag when a name is typed as a spec by hand, so '[' and ']' are refused; --strict
# refuses ',' as well, for a Catch2 whose discovery does not escape it.
#   scripts/check-test-names.sh [--strict] path/to/julia4d_tests
set -uo pipefail
strict=0
if [[ ${1:-} == --strict ]]; then strict=1; shift; fi
bin="${1:?usage: check-test-names.sh [--strict] path/to/julia4d_tests}"
# Catch2 2.x exits with the number of tests listed, at most 255 (CatchAddTests.cmake expects it),
# so any other status (a crash, a failure to start) is an error; checked once they are counted.
names="$("$bin" --list-test-names-only)"
status=$?
count=0 bad=0
while IFS= read -r name; do
  [[ -n "$name" ]] || continue
  count=$((count + 1))
  why=""
  case "$name" in
    *";"*) why="';' splits it into several ctest entries" ;;
    *'\') why="a trailing '\\' escapes the list separator" ;;
    "~"*) why="a leading '~' negates the spec" ;;
    "-"*) why="a leading '-' makes it an option (Catch2: Unrecognised token)" ;;
    "*"* | *"*") why="a '*' at either end is a wildcard" ;;
    *"["* | *"]"*) why="'[' or ']' is read as a tag" ;;
  esac
  if [[ -z "$why" && $strict == 1 ]]; then
    case "$name" in
      *","*) why="',' makes it two test specs (--strict)" ;;
    esac
  fi
  if [[ -n "$why" ]]; then
    echo "check-test-names: unsafe test name \"$name\": $why" >&2
    bad=$((bad + 1))
  fi
done <<<"$names"
if ((status != 0 && status != (count < 255 ? count : 255))); then
  echo "check-test-names: $bin --list-test-names-only failed (exit $status) after listing $count names" >&2
  exit 1
fi
if ((count == 0)); then echo "check-test-names: $bin lists no tests" >&2; exit 1; fi
if ((bad)); then echo "check-test-names: $bad of $count test names are unsafe for catch_discover_tests; rename them" >&2; exit 1; fi
echo "check-test-names: ok ($count test cases)"
