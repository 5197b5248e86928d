#!/usr/bin/env bash
# Load held by a site (issue 25, item 5): conav-load's pilot streams at 1 kHz through nginx
# (deploy/nginx/conav.conf) against three replicas on one PostgreSQL, 16 sessions a replica,
# against the same per-replica load on one replica alone (16 sessions, no nginx), in ROUNDS
# alternating rounds: answered/sent and p50/p99/p99.9 of each, the medians and the ratio of the
# p99s. On loopback; every process this script starts ends with it.
#
#   bash tests/benchmarks/site_load.sh   (after the build; ROUNDS=3 PER_REPLICA=16
#                                         SECONDS_PER_ROUND=5 by default; SITE_SESSIONS
#                                         changes the site's 3 x PER_REPLICA, e.g. to PER_REPLICA
#                                         to see what nginx's hop alone costs)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${BIN:-build/bin}
rounds=${ROUNDS:-3}
per=${PER_REPLICA:-16}
site_sessions=${SITE_SESSIONS:-$((per * 3))}
seconds=${SECONDS_PER_ROUND:-5}
source tests/chaos/site.sh
site_tools site_load
out=$(mktemp -d /tmp/conav-site-load-XXXXXX)
pids=()
cleanup() {
  set +e
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  [ -f "$out/nginx.pid" ] && kill -QUIT "$(cat "$out/nginx.pid")" 2> /dev/null
  as_pg "$pg/pg_ctl" -D "$out/pg" -m immediate stop > /dev/null 2>&1
  wait 2> /dev/null
  rm -rf "$out"
}
trap cleanup EXIT

site_folder "$out"
pg_port=$(free_port)
site_pg_init "$out" "$pg_port"

# Three replicas on the database (limits raised for the load), and one alone (memory store).
limits='  max_sessions: 512\n  max_sessions_per_key: 512\n'
ports=()
for r in r1 r2 r3; do
  ports+=("$(free_port)")
  printf "store: postgresql://conav@127.0.0.1:%s/conav\nserver:\n  replica_name: %s\n$limits" \
    "$pg_port" "$r" > "$out/$r.yaml"
  "$bin/conav-server" --config "$out/$r.yaml" --listen "127.0.0.1:${ports[-1]}" \
    --metrics-listen off > "$out/$r.log" 2>&1 &
  pids+=($!)
done
printf "server:\n$limits" > "$out/alone.yaml"
"$bin/conav-server" --config "$out/alone.yaml" --listen 127.0.0.1:0 --metrics-listen off \
  > "$out/alone.log" 2>&1 &
pids+=($!)
for _ in $(seq 200); do grep -q "listening on" "$out/alone.log" && break; sleep 0.05; done
alone=$(sed -nE 's/^conav-server: listening on (.+)$/\1/p' "$out/alone.log")

# nginx with the deployed site file, its replicas and listen line made loopback ones.
proxy_port=$(free_port)
site_nginx "$out" "$proxy_port" "${ports[@]}"
/usr/sbin/nginx -p "$out" -c "$out/nginx.conf"
proxy=127.0.0.1:$proxy_port
for _ in $(seq 200); do "$bin/conav-ctl" --server "$proxy" health > /dev/null 2>&1 && break; sleep 0.05; done

load() {  # server sessions
  timeout 300 "$bin/conav-load" --server "$1" --no-echo --sessions "$2" --rate-hz 1000 \
    --duration-s "$seconds" --json 2> /dev/null
}
echo "site_load: $rounds alternating rounds of ${seconds} s at 1 kHz a stream"
printf '%-28s %-16s %10s %10s %10s\n' "round" "answered/sent" "p50 us" "p99 us" "p99.9 us"
: > "$out/results"
for i in $(seq "$rounds"); do
  for what in alone site; do
    if [ "$what" = alone ]; then r=$(load "$alone" "$per"); else r=$(load "$proxy" "$site_sessions"); fi
    echo "$what $r" >> "$out/results"
    python3 - "$i" "$what" "$r" "$per" "$site_sessions" << 'EOF'
import json, sys
i, what, r, per, site = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
label = f"{i} {'one replica, ' + str(per) if what == 'alone' else 'nginx + 3 replicas, ' + str(site)} sessions"
print(f"{label:<28} {r['total_received']:>7}/{r['total_sent']:<8} {r['p50_us']:>10.0f} {r['p99_us']:>10.0f} {r['p999_us']:>10.0f}")
EOF
  done
done
python3 - "$out/results" << 'EOF'
import json, statistics, sys
rows = [l.split(" ", 1) for l in open(sys.argv[1])]
by = {"alone": [], "site": []}
for what, r in rows:
    by[what].append(json.loads(r))
med = {k: statistics.median(x["p99_us"] for x in v) for k, v in by.items()}
lost = sum(x["total_sent"] - x["total_received"] for x in by["site"])
print(f"median p99: one replica {med['alone']:.0f} us, the site {med['site']:.0f} us: "
      f"{med['site'] / med['alone']:.2f}x (goal <= 1.5x); unanswered through nginx: {lost}")
EOF
