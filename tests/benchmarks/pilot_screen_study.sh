#!/usr/bin/env bash
# The pilot's screen, measured (docs/camera.md): capture -> painted latency in headless
# Chromium at 0, 150 and 300 ms one way on the station's link (conav-relay), with the camera's
# bandwidth not binding (--camera-max-kbps 4000) and binding (BINDING_KBPS, default 250), and
# what the camera costs the pilot's and the robot's round trips (COST_ROUNDS alternating
# pairs, camera off and on). Both are tests of conav_integration_test left out of CI
# (PilotScreenTest.DISABLED_*): real processes, the same rig as the CI test.
# Run after a build and deploy/install-deps.sh: bash tests/benchmarks/pilot_screen_study.sh
# (SECONDS_PER_RUN=20 BINDING_KBPS=250 COST_ROUNDS=10 by default).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${BIN:-build/bin}
export CONAV_STUDY_SECONDS=${SECONDS_PER_RUN:-20}
export CONAV_BINDING_KBPS=${BINDING_KBPS:-250}
export CONAV_COST_ROUNDS=${COST_ROUNDS:-10}
"$bin/conav_integration_test" --gtest_also_run_disabled_tests \
  --gtest_filter='PilotScreenTest.DISABLED_Study:PilotScreenTest.DISABLED_CameraCost' |
  grep -E '^(pilot screen|camera cost)|FAILED|OK \]'
