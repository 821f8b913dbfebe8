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
# --durations: every run lists its slowest tests, to keep the suite within its budget
.venv/bin/python -m pytest tests/python -q --durations=15 || pytest_rc=$?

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
