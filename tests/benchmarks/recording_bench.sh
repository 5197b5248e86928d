#!/usr/bin/env bash
# What recording costs the pilot: conav-load (one pilot stream at 1 kHz, real sessions) against
# two servers in the same sitting, one not recording and one recording every session
# (recording.all_sessions), in alternating rounds; prints each round's round-trip p50 and
# p99, then the recordings' size per minute of session. Run after a build:
# bash tests/benchmarks/recording_bench.sh (ROUNDS=3 SECONDS_PER_ROUND=20 by default).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin
rounds=${ROUNDS:-3}
seconds=${SECONDS_PER_ROUND:-20}
tmp=$(mktemp -d /tmp/conav-recording-bench-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
mkdir -p "$tmp/recordings"
printf 'recording:\n  dir: %s\n  all_sessions: true\n' "$tmp/recordings" > "$tmp/on.yaml"
printf 'recording:\n  dir: ""\n' > "$tmp/off.yaml"

declare -A address
start() {  # name
  "$bin/conav-server" --config "$tmp/$1.yaml" --listen 127.0.0.1:0 --metrics-listen off \
    > "$tmp/$1.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do grep -q "listening on" "$tmp/$1.log" && break; sleep 0.05; done
  address[$1]=$(sed -nE 's/^conav-server: listening on (.+)$/\1/p' "$tmp/$1.log")
}
start off
start on

echo "round  recording  pilot round trip p50 / p99 (us), 1 kHz for ${seconds} s"
for r in $(seq "$rounds"); do
  for name in off on; do
    "$bin/conav-load" --server "${address[$name]}" --no-echo --duration-s "$seconds" --json |
      sed -nE 's/.*"p50_us":([0-9.]+).*"p99_us":([0-9.]+).*/\1 \2/p' |
      awk -v r="$r" -v n="$name" '{ printf "%5d  %-9s  %8.1f / %8.1f\n", r, n, $1, $2 }'
  done
done
kill "${pids[1]}"  # The recording server: its files are finished at exit.
wait "${pids[1]}" 2>/dev/null || true
bytes=$(du -cb "$tmp"/recordings/*.mcap | tail -1 | cut -f1)
files=$(ls "$tmp"/recordings/*.mcap | wc -l)
awk -v b="$bytes" -v f="$files" -v s="$seconds" \
  'BEGIN { printf "%d recordings, %.1f MB in all: %.1f MB per minute of a 1 kHz pilot stream (each file has its 2,000-node tree once)\n", f, b / 1e6, b / 1e6 / (f * s / 60) }'
