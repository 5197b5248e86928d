#!/usr/bin/env bash
# The main job on the built-in defaults, after a build into ./build: plan the default
# scenario, run the seed's simulation study both ways (CLF only, eq. (11), and CLF + CBF,
# eq. (9)), and draw one trial. Figures and per-trial results go to ./out.
# Exits non-zero when the seed's method (clf-cbf) had a collision.
set -euo pipefail
cd "$(dirname "$0")/.."
sim=build/bin/conav-sim
mkdir -p out
trials=${CONAV_DEMO_TRIALS:-50}

echo "== Planning the default scenario (RRT* from the goal) =="
$sim plan --svg out/plan.svg --export-tree out/tree.json

echo
echo "== The seed's study, RRT* + CLF only (eq. 11): the baseline =="
$sim study --mode clf --trials "$trials" --seed 1 --trials-out out/study-clf.jsonl

echo
echo "== The seed's study, RRT* + CLF + CBF (eq. 9): the method =="
$sim study --mode clf-cbf --trials "$trials" --seed 1 --trials-out out/study-clf-cbf.jsonl \
  | tee out/study-clf-cbf.txt
collisions=$(awk '$1 == "collisions" {print $2}' out/study-clf-cbf.txt)

echo
echo "== One trial, drawn like the seed's Fig. 5 =="
$sim trial --seed 1 --mode clf-cbf --svg out/trial.svg || true

echo
echo "Figures: out/plan.svg, out/trial.svg; per-trial results: out/study-*.jsonl"
if [ "$collisions" != "0" ]; then
  echo "FAILED: the CBF method collided in $collisions trial(s)" >&2
  exit 1
fi
