#!/usr/bin/env bash
# The shield's safety claim at full size: 1,000 trials of the adversarial pilot (it drives at
# the nearest obstacle) with the unicycle, the look-ahead CBF and the shield on, on the seed the
# shield was tuned on (424242) and on one it never saw (20261217); then the agreeable pilot
# with the shield, on both. Prints each run's collisions, goals, minimum clearance and wall
# time; exits 1 if any shielded run collided. CI runs 200 of the adversarial trials on the
# untuned seed (ConavSimStudyTest.TheShieldKeepsTwoHundred...). Run after a build:
#   bash tests/benchmarks/shield_study.sh        (TRIALS=1000 by default)
set -euo pipefail
cd "$(dirname "$0")/../.."
trials=${TRIALS:-1000}
sim=build/bin/conav-sim
[ -x "$sim" ] || { echo "shield_study: build first (README)" >&2; exit 2; }
collided=0
for pilot in adversarial agreeable; do
  for seed in 424242 20261217; do
    json=$("$sim" study --robot unicycle --pilot "$pilot" --shield --trials "$trials" \
      --seed "$seed" --threads 2 --json)
    # Top-level keys come first in their (sorted) object, before "params".
    value() { grep -oE "\"$1\":[-0-9.e+]+" <<< "$json" | head -n 1 | cut -d: -f2; }
    collisions=$(value collisions) goals=$(value reached_goal)
    clearance=$(value min_clearance_m) wall=$(value wall_time_s)
    echo "shield_study: $pilot pilot, seed $seed, $trials trials: $collisions collisions, $goals at the goal, min clearance $clearance m, $wall s"
    [ "$collisions" = 0 ] || collided=1
  done
done
exit "$collided"
