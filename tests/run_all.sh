#!/usr/bin/env bash
# Runs CTest (plugin loading, smoke decks, set-up checks) and pytest (physics) on PYTEST_WORKERS
# pytest-xdist workers (tests/pytest_run.sh), then prints one summary line; exits non-zero if
# anything failed or nothing ran.  The data checks of the committed results (tests/results/, marker
# results_data) are make check-results' (tests/check_results.sh), not this script's.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/pytest_run.sh"   # ROOT, BUILD_DIR, build/env.sh, run_pytest

ctest_log=$(mktemp)
(cd "$BUILD_DIR/plugin" && ctest --output-on-failure) 2>&1 | tee "$ctest_log"
ctest_rc=${PIPESTATUS[0]}
ctest_total=$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\2/p' "$ctest_log")
ctest_failed=$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of.*/\1/p' "$ctest_log")

pytest_log=$(mktemp)
run_pytest "$pytest_log" tests analysis --ignore=tests/results -m "not results_data"

passed=$(( ${ctest_total:-0} - ${ctest_failed:-0} + py_passed ))
failed=$(( ${ctest_failed:-0} + py_failed ))
# a build configured without its tests must not pass as an empty CTest run
if [ "${ctest_total:-0}" -eq 0 ]; then
  echo "run_all: CTest ran no test in $BUILD_DIR/plugin (configure it with -DLUDING_TESTS=on -DLAMMPS_BINARY=...)" >&2
  failed=$(( failed + 1 ))
  ctest_rc=1
fi
echo
echo "summary: $passed passed, $failed failed, $py_skipped skipped"
rm -f "$ctest_log" "$pytest_log"
[ "$ctest_rc" -eq 0 ] && [ "$pytest_rc" -eq 0 ] && [ "$passed" -gt 0 ]
