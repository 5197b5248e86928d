#!/usr/bin/env bash
# What the session store costs the pilot: conav-mock (SESSIONS sessions, each with a pilot
# and a robot stream) against three servers in the same sitting, no store, SQLite and
# PostgreSQL (started here, as user postgres when run as root), in alternating rounds. Prints
# each round's mean pilot round trip (conav-mock's), then the store writer's batches from each
# server's /metrics: count, mean and longest batch. Run after a build: bash
# tests/benchmarks/store_bench.sh (ROUNDS=3 SESSIONS=8 by default).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin
rounds=${ROUNDS:-3}
sessions=${SESSIONS:-8}
# The newest PostgreSQL server Debian installed (/usr/lib/postgresql/N/bin).
pg=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
[ -x "$pg/pg_ctl" ] || { echo "store_bench: no PostgreSQL server (deploy/install-deps.sh)" >&2; exit 2; }
tmp=$(mktemp -d /tmp/conav-store-bench-XXXXXX)
as_pg() { if [ "$(id -u)" = 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi; }
[ "$(id -u)" = 0 ] && chown postgres: "$tmp"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  as_pg "$pg/pg_ctl" -D "$tmp/pg" -m immediate stop > /dev/null 2>&1 || true
  rm -rf "$tmp"
}
trap cleanup EXIT
as_pg "$pg/initdb" -D "$tmp/pg" -A trust -U conav --no-sync > /dev/null
pg_port=$(( (RANDOM % 20000) + 30000 ))
as_pg "$pg/pg_ctl" -D "$tmp/pg" -l "$tmp/pg.log" -w -o "-p $pg_port -k $tmp -c listen_addresses=127.0.0.1" start > /dev/null
"$pg/createdb" -h 127.0.0.1 -p "$pg_port" -U conav conav

declare -A address metrics
start() {  # name, store
  local name=$1 store=$2 mport=$(( (RANDOM % 20000) + 30000 ))
  "$bin/conav-server" --listen 127.0.0.1:0 --metrics-listen "127.0.0.1:$mport" --store "$store" \
    > "$tmp/$name.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do grep -q "listening on" "$tmp/$name.log" && break; sleep 0.05; done
  address[$name]=$(sed -nE 's/^conav-server: listening on (.+)$/\1/p' "$tmp/$name.log")
  metrics[$name]=127.0.0.1:$mport
}
start memory memory
start sqlite "sqlite://$tmp/sessions.db"
start postgres "postgresql://conav@127.0.0.1:$pg_port/conav"

echo "round  store     mean pilot round trip (us)"
for r in $(seq "$rounds"); do
  for name in memory sqlite postgres; do
    rtt=$("$bin/conav-mock" --server "${address[$name]}" --sessions "$sessions" --json |
          sed -nE 's/^\{"collisions":[0-9]+,"failed":([0-9]+),"mean_round_trip_us":([0-9.]+).*/\2 (failed \1)/p')
    printf "%5d  %-8s  %s\n" "$r" "$name" "$rtt"
  done
done
sleep 1.5  # The servers' gauges are set once a second.
for name in sqlite postgres; do
  m=$(curl -s "http://${metrics[$name]}/metrics" | grep '^conav_store{')
  get() { awk -v k="kind=\"$1\"" 'index($0, k) { print $2 }' <<<"$m"; }
  awk -v n="$name" -v b="$(get batches)" -v t="$(get batch_seconds_total)" -v x="$(get max_batch_seconds)" \
      -v rec="$(get records)" -v f="$(get failures)" \
      'BEGIN { printf "%s: %d batches, %d records, mean %.2f ms, longest %.2f ms, %d failed\n", n, b, rec, 1000 * t / b, 1000 * x, f }'
done
