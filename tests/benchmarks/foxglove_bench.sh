#!/usr/bin/env bash
# What the Foxglove endpoint costs the pilot's round trip (docs/foxglove.md): one server with
# foxglove_listen; for 1 and 16 sessions x 1 kHz (conav-load --no-echo), ROUNDS rounds, each
# of three runs back to back: no Foxglove client, one subscribed to everything conav-load's
# sessions advertise (tests/browser/foxglove_client.mjs, Foxglove's own client), and one that
# subscribes to everything and never reads (--slow: a dead link). Prints each run's p50 / p99
# and the medians, spread and ratios of the p99s.
# The client shares this machine's cores with the server and conav-load; CLIENT_IDLE=1 runs
# it at SCHED_IDLE (chrt -i 0), which stands for a Foxglove on the operator's own machine:
# what is left is the server's own cost.
# Run after a build and deploy/install-deps.sh: bash tests/benchmarks/foxglove_bench.sh
# (ROUNDS=5 SESSIONS="1 16" SECONDS_PER_ROUND=3 CLIENT_IDLE=0 by default).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${BIN:-build/bin}
rounds=${ROUNDS:-5}
sessions_list=${SESSIONS:-1 16}
seconds=${SECONDS_PER_ROUND:-3}
client_prefix=""
[[ "${CLIENT_IDLE:-0}" == 1 ]] && client_prefix="chrt -i 0"
tmp=$(mktemp -d /tmp/conav-foxglove-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
printf 'server:\n  max_sessions: 512\n  max_sessions_per_key: 512\n' > "$tmp/server.yaml"
"$bin/conav-server" --config "$tmp/server.yaml" --listen 127.0.0.1:0 --metrics-listen off \
  --foxglove-listen 127.0.0.1:0 > "$tmp/server.log" 2>&1 &
pids+=($!)
for _ in $(seq 200); do grep -q "Foxglove WebSocket on" "$tmp/server.log" && break; sleep 0.05; done
address=$(sed -nE 's/^conav-server: listening on (.+)$/\1/p' "$tmp/server.log")
url=$(sed -nE 's/^conav-server: Foxglove WebSocket on (.+)$/\1/p' "$tmp/server.log")
[[ -n "$url" ]] || { cat "$tmp/server.log"; exit 1; }
load() {  # sessions -> "p50 p99"
  "$bin/conav-load" --server "$address" --no-echo --duration-s "$seconds" --sessions "$1" --json |
    python3 -c "import json,sys; j=json.load(sys.stdin); print(j['p50_us'], j['p99_us'], j['total_received'], j['total_sent'])"
}
for n in $sessions_list; do
  echo "$n session(s) x 1 kHz, ${seconds} s rounds: p50 / p99 (us), answered/sent"
  none=()
  reading=()
  dead=()
  for r in $(seq "$rounds"); do
    read -r p50 p99 got sent < <(load "$n")
    none+=("$p99")
    printf '  round %d  no client:    %8.1f / %8.1f  %s/%s\n' "$r" "$p50" "$p99" "$got" "$sent"
    for mode in reading dead; do
      flag=""
      [[ "$mode" == dead ]] && flag="--slow"
      (cd tests/browser && exec $client_prefix node foxglove_client.mjs "$url" foxglove.websocket.v1 600 $flag) \
        > "$tmp/client.out" 2>&1 &
      client=$!
      pids+=("$client")
      for _ in $(seq 200); do grep -q ready "$tmp/client.out" && break; sleep 0.05; done
      read -r p50 p99 got sent < <(load "$n")
      kill "$client" 2>/dev/null || true
      wait "$client" 2>/dev/null || true
      if [[ "$mode" == dead ]]; then dead+=("$p99"); else reading+=("$p99"); fi
      printf '  round %d  %-12s %8.1f / %8.1f  %s/%s\n' "$r" "$mode client:" "$p50" "$p99" "$got" "$sent"
    done
  done
  python3 - "${none[*]}" "${reading[*]}" "${dead[*]}" <<'PY'
import statistics, sys
a, b, c = [list(map(float, s.split())) for s in sys.argv[1:]]
m = statistics.median
print(f"  median p99 (us): {m(a):.1f} no client, {m(b):.1f} reading ({m(b) / m(a):.2f}x), "
      f"{m(c):.1f} dead ({m(c) / m(a):.2f}x); rounds {min(a):.0f}-{max(a):.0f} / "
      f"{min(b):.0f}-{max(b):.0f} / {min(c):.0f}-{max(c):.0f}")
PY
done
