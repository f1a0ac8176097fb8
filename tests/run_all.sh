#!/usr/bin/env bash
# Runs CTest (plugin loading, smoke decks, set-up checks) and pytest (physics),
# then prints one summary line; exits non-zero if anything failed or nothing ran.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
source "$BUILD_DIR/env.sh"

ctest_log=$(mktemp)
(cd "$BUILD_DIR/plugin" && ctest --output-on-failure) 2>&1 | tee "$ctest_log"
ctest_rc=${PIPESTATUS[0]}
ctest_total=$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\2/p' "$ctest_log")
ctest_failed=$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of.*/\1/p' "$ctest_log")

pytest_log=$(mktemp)
(cd "$ROOT" && python -m pytest tests analysis -q -p no:cacheprovider) 2>&1 | tee "$pytest_log"
pytest_rc=${PIPESTATUS[0]}
# pytest's closing line, e.g. "3 failed, 52 passed, 1 skipped, 2 errors in 9.81s"
closing=$(grep -E '^(=+ )?[0-9]+ [a-z]+.* in [0-9.]+s' "$pytest_log" | tail -1)
count() { grep -Eo "[0-9]+ $1" <<<"$closing" | cut -d' ' -f1; }
py_passed=$(count passed)
py_failed=$(( $(count failed || echo 0) + $(count error || echo 0) ))
py_skipped=$(count skipped)

passed=$(( ${ctest_total:-0} - ${ctest_failed:-0} + ${py_passed:-0} ))
failed=$(( ${ctest_failed:-0} + ${py_failed:-0} ))
# a build configured without its tests must not pass as an empty CTest run
if [ "${ctest_total:-0}" -eq 0 ]; then
  echo "run_all: CTest ran no test in $BUILD_DIR/plugin (configure it with -DLUDING_TESTS=on -DLAMMPS_BINARY=...)" >&2
  failed=$(( failed + 1 ))
  ctest_rc=1
fi
echo
echo "summary: $passed passed, $failed failed, ${py_skipped:-0} skipped"
rm -f "$ctest_log" "$pytest_log"
[ "$ctest_rc" -eq 0 ] && [ "$pytest_rc" -eq 0 ] && [ "$passed" -gt 0 ]
