#!/usr/bin/env bash
# Line coverage of the test suite: what the tests run of the project's own code (shm, config,
# behaviours, rt, drivers, tools; not the tests, the benchmarks or the generated protobuf code).
# Installs what `tools/setup.sh` does and gcovr (Debian's), builds the `coverage` preset (GCC,
# --coverage, -O1), runs every test of it from zero counts, and prints the share of lines run and
# each file the tests do not run all of, the least covered last. Programs the tests start
# (`archangel` run by the command-line and daemon tests) count too. Idempotent.
#
#   tools/coverage.sh              install, build, run the tests, print the table
#   tools/coverage.sh -- ARGS      the same with ctest ARGS (e.g. -R Engine: what those tests cover)
#
# Also written: build/coverage/coverage.html (a page per file, its lines marked) and
# build/coverage/coverage.txt (the table). The fuzzers are not counted: they are a build of their own.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

ctest_args=()
if [ "${1:-}" = "--" ]; then
  shift
  ctest_args=("$@")
elif [ $# -gt 0 ]; then
  echo "usage: tools/coverage.sh [-- CTEST_ARGS...]" >&2
  exit 2
fi

tools/setup.sh deps gcovr

jobs=$(nproc 2>/dev/null || echo 2)
out=build/coverage
cmake --preset coverage >/dev/null
# Counts of this run only. Before the build as well: the build runs the test programs to list their
# tests, and counts left by an earlier build of a changed file would not fit it (gcov says so).
find "$out" -name '*.gcda' -delete
cmake --build --preset coverage -j "$jobs"
find "$out" -name '*.gcda' -delete
status=0
ctest --preset coverage -j "$jobs" "${ctest_args[@]}" || status=$?

filter='(shm|config|behaviours|rt|drivers|tools)/'
gcovr --root "$here" "$out" --filter "$filter" --exclude '.*\.pb\.(h|cc)$' -j "$jobs" --print-summary \
  --html-details "$out/coverage.html" --txt "$out/coverage.txt" --csv "$out/coverage.csv" | sed -n 1p
# The files the tests do not run all of, the least covered last (the missing lines: coverage.txt).
awk -F, 'NR > 1 && $3 < $2 { printf "%6.1f%%  %5d of %5d lines  %s\n", 100 * $3 / $2, $3, $2, $1 }' \
  "$out/coverage.csv" | sort -t% -k1,1nr
echo "coverage: the table is in $out/coverage.txt, each file's lines in $out/coverage.html"
if [ "$status" -ne 0 ]; then
  echo "coverage: some tests failed (ctest exit $status): the figures are of a run that did not pass" >&2
fi
exit "$status"
