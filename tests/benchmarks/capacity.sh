#!/usr/bin/env bash
# Isolation and capacity of the pilot's stream (docs/threading.md), with the fair baseline:
#  (a) one stream (and 16: more busy threads than cores) at 1 kHz with and without a
#      20,000-node plan, for each planner_priority: a fresh server per pair (so the plan
#      really plans), the two rounds back to back, PAIRS pairs; prints each pair, the medians
#      and the ratio of the p99s, and how long the plan took.
#  (b) N sessions x 1 kHz against conav-load's bare echo process at the same load, ROUNDS
#      alternating rounds each: answered/sent, p50/p99/p99.9, and CPU per command of the
#      server and of the echo (utime + stime from /proc over the run / commands answered).
# Run after a build: bash tests/benchmarks/capacity.sh [a|b|ab] (PAIRS=5 ROUNDS=3
# SESSIONS="16 32 64" A_SESSIONS="1 16" PRIORITIES="normal batch idle" SECONDS_PER_ROUND=2
# by default).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${BIN:-build/bin}
parts=${1:-ab}
pairs=${PAIRS:-5}
rounds=${ROUNDS:-3}
sessions_list=${SESSIONS:-16 32 64}
priorities=${PRIORITIES:-normal batch idle}
a_sessions_list=${A_SESSIONS:-1 16}
seconds=${SECONDS_PER_ROUND:-2}  # A 20,000-node plan takes ~2.3 s here: it covers the round.
tmp=$(mktemp -d /tmp/conav-capacity-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT

server_pid=""
server_address=""
start_server() {  # priority
  printf 'server:\n  planner_priority: %s\n  max_tree_nodes: 20000\n  max_sessions: 512\n  max_sessions_per_key: 512\n' \
    "$1" > "$tmp/server.yaml"
  "$bin/conav-server" --config "$tmp/server.yaml" --listen 127.0.0.1:0 --metrics-listen off \
    > "$tmp/server.log" 2>&1 &
  server_pid=$!
  pids+=("$server_pid")
  for _ in $(seq 200); do grep -q "listening on" "$tmp/server.log" && break; sleep 0.05; done
  server_address=$(sed -nE 's/^conav-server: listening on (.+)$/\1/p' "$tmp/server.log")
  [[ -n "$server_address" ]] || { cat "$tmp/server.log"; exit 1; }
}
stop_server() {
  kill "$server_pid" 2>/dev/null || true
  wait "$server_pid" 2>/dev/null || true
}
cpu_ticks() {  # pid: utime + stime, in clock ticks
  awk '{ print $14 + $15 }' "/proc/$1/stat"
}
field() {  # json key
  python3 -c "import json,sys; print(json.load(sys.stdin)['$1'])"
}

if [[ "$parts" == *a* ]]; then
  for a_sessions in $a_sessions_list; do
  echo "(a) $a_sessions stream(s) at 1 kHz, ${seconds} s rounds; p99 (us) without / with a 20,000-node plan"
  for priority in $priorities; do
    plain=()
    loaded=()
    waits=()
    for pair in $(seq "$pairs"); do
      start_server "$priority"
      a=$("$bin/conav-load" --server "$server_address" --no-echo --duration-s "$seconds" \
        --sessions "$a_sessions" --json)
      b=$("$bin/conav-load" --server "$server_address" --no-echo --duration-s "$seconds" \
        --sessions "$a_sessions" --plan-nodes 20000 --json)
      stop_server
      plain+=("$(field p99_us <<< "$a")")
      loaded+=("$(field p99_us <<< "$b")")
      waits+=("$(field plan_wait_s <<< "$b")")
      printf '  %-6s pair %d: %8.1f / %8.1f  (plan %.2f s)\n' "$priority" "$pair" \
        "${plain[-1]}" "${loaded[-1]}" "${waits[-1]}"
    done
    python3 - "$priority" "${plain[*]}" "${loaded[*]}" "${waits[*]}" <<'EOF'
import statistics, sys
name, a, b, w = sys.argv[1], *[list(map(float, s.split())) for s in sys.argv[2:]]
ma, mb = statistics.median(a), statistics.median(b)
print(f"  {name:6s} median p99 {ma:.1f} / {mb:.1f} us: {mb / ma:.2f}x "
      f"(pairs {min(y / x for x, y in zip(a, b)):.2f}-{max(y / x for x, y in zip(a, b)):.2f}x); "
      f"plan {statistics.median(w):.2f} s (max {max(w):.2f} s)")
EOF
  done
  done
fi

if [[ "$parts" == *b* ]]; then
  priority=${PRIORITY:-$(sed -nE 's/^  planner_priority: ([a-z]+).*/\1/p' deploy/server.yaml)}
  echo "(b) N sessions x 1 kHz against the echo, ${rounds} alternating rounds of ${seconds} s"
  echo "    sessions  answered/sent  p50 / p99 / p99.9 (us)  echo p50 / p99  p99 ratio  CPU us/command server / echo"
  "$bin/conav-load" serve-echo > "$tmp/echo.log" 2>&1 &
  echo_pid=$!
  pids+=("$echo_pid")
  for _ in $(seq 100); do grep -q "listening on" "$tmp/echo.log" && break; sleep 0.05; done
  echo_address=$(sed -nE 's/^conav-load: echo listening on (.+)$/\1/p' "$tmp/echo.log")
  hz=$(getconf CLK_TCK)
  for n in $sessions_list; do
    start_server "$priority"
    s0=$(cpu_ticks "$server_pid")
    e0=$(cpu_ticks "$echo_pid")
    out=$("$bin/conav-load" --server "$server_address" --echo-server "$echo_address" \
      --sessions "$n" --rounds "$rounds" --duration-s "$seconds" --json)
    s1=$(cpu_ticks "$server_pid")
    e1=$(cpu_ticks "$echo_pid")
    stop_server
    python3 - "$n" "$out" "$((s1 - s0))" "$((e1 - e0))" "$hz" <<'EOF'
import json, sys
n, j, s, e, hz = sys.argv[1], json.loads(sys.argv[2]), *map(int, sys.argv[3:])
total = j["total_received"]
echo_total = j["echo_received"] * j["rounds"]
print(f"    {n:>8}  {j['total_received']}/{j['total_sent']}  "
      f"{j['p50_us']:.0f} / {j['p99_us']:.0f} / {j['p999_us']:.0f}  "
      f"{j['echo_p50_us']:.0f} / {j['echo_p99_us']:.0f}  {j['p99_ratio']:.2f}x  "
      f"{s / hz / total * 1e6:.1f} / {e / hz / max(echo_total, 1) * 1e6:.1f}")
EOF
  done
fi
