# Sourced (not run) by tests/run_all.sh and tests/check_results.sh: how they run pytest in
# parallel, and the counts of its closing line.  Shell only.
#
# It sets ROOT (the checkout) and BUILD_DIR (default ROOT/build) and sources build/env.sh.
#
# PYTEST_WORKERS  pytest-xdist workers (default: JOBS, else the number of cores; 0 runs the tests
#                 in one process, in order)
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
source "$BUILD_DIR/env.sh"
PYTEST_WORKERS=${PYTEST_WORKERS:-${JOBS:-$(nproc 2>/dev/null || echo 2)}}
# whole files per worker (a module's fixtures run once), in the order tests/conftest.py gives them
# (the slowest first), not xdist's own order by number of tests per file
PYTEST_PARALLEL=(-n "$PYTEST_WORKERS" --dist loadfile --no-loadscope-reorder)

# run_pytest LOG ARGS...: python -m pytest ARGS in the project's root, shown and kept in LOG;
# sets pytest_rc and, from pytest's closing line (e.g. "3 failed, 52 passed, 1 skipped, 2 errors
# in 9.81s"), py_passed, py_failed (failures and errors) and py_skipped.  A run that ends without
# the closing line or with a non-zero exit but no failure (a usage error, no test collected, an
# interrupted or crashed session) counts as one failure, said on stderr.
run_pytest() {
  local log=$1
  shift
  (cd "$ROOT" && python -m pytest -q -p no:cacheprovider "${PYTEST_PARALLEL[@]}" "$@") 2>&1 | tee "$log"
  pytest_rc=${PIPESTATUS[0]}
  local closing
  closing=$(grep -E '^(=+ )?[0-9]+ [a-z]+.* in [0-9.]+s' "$log" | tail -1)
  _count() { grep -Eo "[0-9]+ $1" <<<"$closing" | cut -d' ' -f1 | head -1; }
  py_passed=$(_count passed)
  py_passed=${py_passed:-0}
  py_skipped=$(_count skipped)
  py_skipped=${py_skipped:-0}
  local f e
  f=$(_count failed)
  e=$(_count error)
  py_failed=$(( ${f:-0} + ${e:-0} ))
  if [ "$pytest_rc" -ne 0 ] && [ "$py_failed" -eq 0 ]; then
    echo "pytest exited with status $pytest_rc and no failed test (usage error, nothing collected, or the session stopped): counted as a failure" >&2
    py_failed=1
  fi
}
