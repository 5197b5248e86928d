#!/usr/bin/env bash
# The integration tests on a busy machine: ctest's non-unit tests (integration and deploy,
# one at a time, as the README's test command runs them) while two CPU-bound processes
# (stress-ng --cpu 2, one per core here) run beside them, ROUNDS times in a row (3 by
# default). Exits non-zero at the first red round. Run after a build:
#   bash tests/ci_under_load.sh            (ROUNDS=3; CTEST_ARGS="-R Restart" narrows it)
# Needs stress-ng (deploy/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${ROUNDS:-3}
command -v stress-ng > /dev/null || { echo "ci_under_load: no stress-ng" >&2; exit 2; }
[ -d build ] || { echo "ci_under_load: build first (README)" >&2; exit 2; }
stress_pid=
stop_stress() { [ -n "$stress_pid" ] && kill "$stress_pid" 2> /dev/null && wait "$stress_pid" 2> /dev/null || true; }
trap stop_stress EXIT
for round in $(seq 1 "$rounds"); do
  stress-ng --cpu 2 --cpu-method matrixprod --quiet &
  stress_pid=$!
  start=$(date +%s)
  # shellcheck disable=SC2086
  if ctest --test-dir build -LE unit --output-on-failure ${CTEST_ARGS:-} > "build/ci_under_load_$round.log" 2>&1; then
    verdict=green
  else
    verdict=red
  fi
  stop_stress
  stress_pid=
  summary=$(grep -E '^[0-9]+% tests passed' "build/ci_under_load_$round.log" || echo "no summary")
  echo "ci_under_load: round $round of $rounds under stress-ng --cpu 2: $verdict in $(( $(date +%s) - start )) s ($summary)"
  if [ "$verdict" = red ]; then
    grep -E '^\s+[0-9]+ - .*\(Failed|Timeout\)' "build/ci_under_load_$round.log" || true
    echo "ci_under_load: the log is build/ci_under_load_$round.log"
    exit 1
  fi
done
