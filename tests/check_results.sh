#!/usr/bin/env bash
# make check-results: the data checks of the committed results under results/ -- every test under
# tests/results/ (a new check goes there as a test file) and any test elsewhere marked
# @pytest.mark.results_data -- on PYTEST_WORKERS pytest-xdist workers (tests/pytest_run.sh).
# They re-read or re-run every committed result, so make test leaves them out.  Prints one summary
# line; exits non-zero if anything failed or nothing ran.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/pytest_run.sh"   # ROOT, BUILD_DIR, build/env.sh, run_pytest

log=$(mktemp)
run_pytest "$log" tests -m results_data
failed=$py_failed
if [ "$py_passed" -eq 0 ] && [ "$failed" -eq 0 ]; then
  echo "check_results: no data check ran" >&2
  failed=1
fi
echo
echo "summary: $py_passed passed, $failed failed, $py_skipped skipped"
rm -f "$log"
[ "$pytest_rc" -eq 0 ] && [ "$failed" -eq 0 ] && [ "$py_passed" -gt 0 ]
