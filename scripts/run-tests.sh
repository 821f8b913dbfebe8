#!/usr/bin/env bash
# The whole test suite: installs and builds (setup.sh), then C++ unit tests (ctest) and
# the Python tests (pytest, which drive build/bin/sph-ale). Fails if any test fails or if
# either runner finds no test at all.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${JOBS:-2}"

bash scripts/setup.sh

ctest_rc=0
ctest --test-dir build --output-on-failure --no-tests=error -j"$JOBS" || ctest_rc=$?

pytest_rc=0
# The test files go to JOBS workers (pytest-xdist), each file whole to one worker (its
# module fixtures run once), longest first (conftest.py, SLOWEST_FIRST), and every run on one
# OpenMP thread (two workers of two threads each would oversubscribe the cores); the times
# measured both ways: docs/validation.md, the suite's row of "Where each target stands".
# --durations: every run lists its slowest tests, to keep the suite within its budget.
OMP_NUM_THREADS=1 .venv/bin/python -m pytest tests/python -q --durations=15 \
  -n "$JOBS" --dist loadfile --no-loadscope-reorder || pytest_rc=$?

status=0
if [ "$ctest_rc" -ne 0 ]; then
  echo "[run-tests] ctest failed (exit $ctest_rc)" >&2
  status=1
fi
if [ "$pytest_rc" -eq 5 ]; then
  echo "[run-tests] pytest collected no tests (exit 5): that is a failure" >&2
  status=1
elif [ "$pytest_rc" -ne 0 ]; then
  echo "[run-tests] pytest failed (exit $pytest_rc)" >&2
  status=1
fi
[ "$status" -eq 0 ] && echo "[run-tests] all tests passed"
exit "$status"
