#!/usr/bin/env bash
# A soak of one conav-server (docs/threading.md): first a flood of FLOOD (200) sessions, each
# on a 2,000-node tree of its own, that all close (RSS before, with them, and 10 s after);
# then SESSIONS (16) pilot streams at 1 kHz (conav-load) for DURATION_S (1800) with churn: a
# session closed and one created every 10 s (a new seed: a new tree, so the cache turns over),
# sampling the server's RSS and CPU every 10 s. Prints the samples and the verdict: RSS after
# the first minute stays within 10 % (and 16 MB) of its first-minute value, and every command
# was answered. The default tree budget (tree_cache_mb 256) holds. Run after a build:
#   bash tests/benchmarks/soak.sh   (FLOOD=200 SESSIONS=16 DURATION_S=1800 by default)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${BIN:-build/bin}
flood=${FLOOD:-200}
sessions=${SESSIONS:-16}
duration=${DURATION_S:-1800}
[ -x "$bin/conav-server" ] || { echo "soak: build first (README)" >&2; exit 2; }
dir=$(mktemp -d /tmp/conav-soak-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
printf 'server:\n  max_sessions: 512\n  max_sessions_per_key: 512\n' > "$dir/server.yaml"
"$bin/conav-server" --config "$dir/server.yaml" --listen 127.0.0.1:0 --metrics-listen off \
  --store memory > "$dir/server.out" 2> "$dir/server.err" &
server=$!
pids+=("$server")
for _ in $(seq 100); do grep -q "listening on" "$dir/server.out" && break; sleep 0.1; done
address=$(sed -nE 's/^conav-server: listening on (.+)$/\1/p' "$dir/server.out")
[[ -n "$address" ]] || { cat "$dir/server.err"; exit 1; }
rss() { awk '/VmRSS/ {printf "%.1f", $2 / 1024}' "/proc/$server/status"; }
ticks() { awk '{ print $14 + $15 }' "/proc/$server/stat"; }
ctl() { "$bin/conav-ctl" --server "$address" "$@"; }
create() {  # seed -> "id token"
  ctl create-session --nodes 2000 --seed "$1" | awk '/^(session|token)/ {printf "%s ", $2}'
}
wait_planned() {  # file of "id token" lines: each session's tree ready
  while read -r id token; do
    for _ in $(seq 600); do
      ctl get "$id" --token "$token" | grep -q planning || break
      sleep 0.1
    done
  done < "$1"
}

echo "soak: RSS at start $(rss) MB"
: > "$dir/flood"
for i in $(seq "$flood"); do echo "$(create "$i")" >> "$dir/flood"; done
wait_planned "$dir/flood"
echo "soak: with $flood sessions on trees of their own: $(rss) MB"
while read -r id token; do ctl close "$id" --token "$token" > /dev/null; done < "$dir/flood"
sleep 10
echo "soak: 10 s after they all closed: $(rss) MB (tree_cache_mb 256 of them may stay cached)"

"$bin/conav-load" --server "$address" --no-echo --sessions "$sessions" --rate-hz 1000 \
  --duration-s "$duration" --json > "$dir/load.json" 2> "$dir/load.err" &
load=$!
pids+=("$load")
churn=()
seed=100000
for _ in 1 2 3 4; do churn+=("$(create $((seed++)))"); done
hz=$(getconf CLK_TCK)
last=$(ticks)
echo "soak: $sessions x 1 kHz for $duration s, a session closed and one created every 10 s"
echo "   t_s  rss_mb  cpu_%"
first_minute=""
max_after=0
for t in $(seq 10 10 "$duration"); do
  sleep 10
  kill -0 "$load" 2>/dev/null || break
  read -r id token <<< "${churn[0]}"
  ctl close "$id" --token "$token" > /dev/null
  churn=("${churn[@]:1}" "$(create $((seed++)))")
  now=$(ticks)
  r=$(rss)
  cpu=$(awk -v d=$((now - last)) -v hz="$hz" 'BEGIN { print d * 100 / (hz * 10) }')
  printf '%6d  %6s  %5.1f\n' "$t" "$r" "$cpu"
  last=$now
  if (( t == 60 )); then first_minute=$r; fi
  if (( t > 60 )); then max_after=$(python3 -c "print(max($max_after, $r))"); fi
done
wait "$load" || true
python3 - "$dir/load.json" "${first_minute:-0}" "$max_after" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
first, top = float(sys.argv[2]), float(sys.argv[3])
answered = j["total_received"] == j["total_sent"]
flat = top <= max(first * 1.10, first + 16.0)
print(f"soak: commands sent {j['total_sent']}, answered {j['total_received']}")
print(f"soak: RSS at 1 min {first:.1f} MB, highest after {top:.1f} MB "
      f"(bound: +10 % or +16 MB): {'flat' if flat else 'GREW'}")
sys.exit(0 if answered and flat else 1)
PY
