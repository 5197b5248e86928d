#!/usr/bin/env bash
# The chaos run (issue 25): PostgreSQL, three conav-server replicas (r1-r3, each reaching the
# database through its own conav-relay) and nginx with deploy/nginx/conav.conf, on loopback;
# SESSIONS sessions driven at once through nginx (conav-robot + conav-station, a new session
# for every trip: churn), and a fault every FAULT_EVERY_S seconds for DURATION_S seconds,
# drawn in turn from: SIGKILL a replica (restarted 2-5 s later), SIGSTOP a replica for 3 s,
# SIGKILL PostgreSQL (restarted 2 s later), cut a replica's database link for 3 s (its relay
# SIGSTOPped: the bytes are held, as in a partition TCP has not given up on), nginx -s reload,
# and restarting all three replicas at once. Then tests/chaos/chaos_check.py checks the
# invariants on the logs and prints the table; exit 0 only when every one held.
#
#   bash tests/chaos/chaos_run.sh [--build DIR] [--out DIR] [--sessions N]
#                                 [--fault-every-s S] [--duration-s T]
#
# Defaults: --build build, --out a new folder under /tmp (kept, printed), --sessions 8,
# --fault-every-s 20, --duration-s 600. Every loop is bounded; loopback only.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build out="" sessions=8 fault_every=20 duration=600
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --sessions) sessions=$2; shift 2 ;;
    --fault-every-s) fault_every=$2; shift 2 ;;
    --duration-s) duration=$2; shift 2 ;;
    *) echo "chaos_run: unknown argument $1 (see the script's first lines)" >&2; exit 2 ;;
  esac
done
for n in "$sessions" "$fault_every" "$duration"; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "chaos_run: '$n' is not a positive whole number" >&2; exit 2; }
done
bin=$build/bin
for b in conav-server conav-ctl conav-robot conav-station conav-relay; do
  [ -x "$bin/$b" ] || { echo "chaos_run: no $bin/$b (build first)" >&2; exit 2; }
done
source tests/chaos/site.sh
site_tools chaos_run
[ -n "$out" ] || out=$(mktemp -d /tmp/conav-chaos-XXXXXX)
mkdir -p "$out"
out=$(cd "$out" && pwd)
lease_s=1.0 pilot_timeout_s=0.2
echo "chaos_run: logs in $out"

# Times in the logs are the steady clock's (the drive logs' and the stations' stamps), read
# cheaply: bash's $EPOCHREALTIME less the offset measured once here (a python3 start per
# stamp would put ~0.1 s of error in each on a busy machine).
offset=$(python3 -c 'import time; print(f"{time.time() - time.monotonic():.6f}")')
now() { awk -v t="$EPOCHREALTIME" -v o="$offset" 'BEGIN { printf "%.6f\n", t - o }'; }
stamp() { echo "$EPOCHREALTIME"; }  # Taken at once; made steady by steady_of.
steady_of() { awk -v t="$1" -v o="$offset" 'BEGIN { printf "%.6f\n", t - o }'; }
# Waits (at most 10 s) for "listening on ADDRESS" in a log; prints the address.
address_in() {
  for _ in $(seq 200); do
    local a
    a=$(sed -nE 's/^conav-[a-z]+: listening on (.+)$/\1/p' "$1" | tail -n 1)
    [ -n "$a" ] && { echo "$a"; return 0; }
    sleep 0.05
  done
  echo "chaos_run: nothing listening in $1" >&2
  return 1
}

declare -A server_pid relay_pid port relay_at
slot_pids=()
pg_dir=$out/pg
cleanup() {
  set +e
  for p in "${slot_pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  for r in r1 r2 r3; do
    kill -CONT "${server_pid[$r]:-0}" "${relay_pid[$r]:-0}" 2> /dev/null
    kill -TERM "${server_pid[$r]:-0}" "${relay_pid[$r]:-0}" 2> /dev/null
  done
  [ -f "$out/nginx.pid" ] && kill -QUIT "$(cat "$out/nginx.pid")" 2> /dev/null
  as_pg "$pg/pg_ctl" -D "$pg_dir" -m immediate stop > /dev/null 2>&1
  wait 2> /dev/null
}
trap cleanup EXIT

# PostgreSQL, as user postgres when run as root.
site_folder "$out"
pg_port=$(free_port)
site_pg_init "$out" "$pg_port"

# A relay and a replica each; every replica keeps its port across restarts (nginx lists it).
start_replica() {  # name
  local r=$1
  "$bin/conav-server" --config "$out/$r.yaml" --listen "127.0.0.1:${port[$r]}" \
    --metrics-listen off >> "$out/$r.log" 2>&1 &
  server_pid[$r]=$!
  echo "$(now) start $r ${server_pid[$r]}" >> "$out/replicas.log"
}
for r in r1 r2 r3; do
  "$bin/conav-relay" --listen 127.0.0.1:0 --target "127.0.0.1:$pg_port" > "$out/relay-$r.log" 2>&1 &
  relay_pid[$r]=$!
  relay_at[$r]=$(address_in "$out/relay-$r.log")
  port[$r]=$(free_port)
  printf 'store: postgresql://conav@%s/conav\nserver:\n  replica_name: %s\n  lease_s: %s\n  pilot_timeout_s: %s\n' \
    "${relay_at[$r]}" "$r" "$lease_s" "$pilot_timeout_s" > "$out/$r.yaml"
  start_replica "$r"
done
for r in r1 r2 r3; do address_in "$out/$r.log" > /dev/null; done

# nginx with the deployed site file, its replicas and listen line made loopback ones.
proxy_port=$(free_port)
proxy=127.0.0.1:$proxy_port
site_nginx "$out" "$proxy_port" "${port[r1]}" "${port[r2]}" "${port[r3]}"
nginx_cmd=(/usr/sbin/nginx -p "$out" -c "$out/nginx.conf")
"${nginx_cmd[@]}" -t > /dev/null 2>&1 || { "${nginx_cmd[@]}" -t; exit 2; }
"${nginx_cmd[@]}"  # Daemonizes: a master (nginx.pid) and its worker; cleanup() ends both.
ctl() { timeout 20 "$bin/conav-ctl" --server "$proxy" "$@"; }
for _ in $(seq 200); do ctl health > /dev/null 2>&1 && break; sleep 0.05; done
ctl health > /dev/null

# The sessions: each slot drives trip after trip, a new session each, until the end.
t_end=$(awk -v n="$(now)" -v d="$duration" 'BEGIN { printf "%.6f", n + d }')
before() { awk -v n="$(now)" -v t="$1" 'BEGIN { exit !(n < t) }'; }  # Now is before $1.
: > "$out/trips.log"
# Each slot's open session ("ID TOKEN") is in open-SLOT while its trip lasts.
slot() {  # number
  trap 'kill -TERM $robot $station 2> /dev/null; exit 0' TERM
  local robot=0 station=0
  while before "$t_end"; do
    local made id token begin outcome
    made=$(ctl --json create-session --turn-toward-safe-velocity --nodes 2000 2> /dev/null) || { sleep 1; continue; }
    id=$(python3 -c 'import json, sys; print(json.loads(sys.argv[1])["session_id"])' "$made")
    token=$(python3 -c 'import json, sys; print(json.loads(sys.argv[1])["token"])' "$made")
    echo "$id $token" > "$out/open-$1"
    begin=$(now)
    "$bin/conav-robot" --server "$proxy" --session "$id" --token "$token" \
      --drive-log "$out/drive-$id.jsonl" 2>> "$out/robot-$1.log" &
    robot=$!
    timeout 120 "$bin/conav-station" --server "$proxy" --session "$id" --token "$token" \
      --exit-at-goal > /dev/null 2>> "$out/station-$1.log" &
    station=$!
    if wait $station; then outcome=goal; else outcome=exit-$?; fi
    kill -TERM $robot 2> /dev/null; wait $robot 2> /dev/null || true
    echo "$1 $id $begin $(now) $outcome" >> "$out/trips.log"
    rm -f "$out/open-$1"
    ctl close "$id" --token "$token" > /dev/null 2>&1 || true
  done
}
for i in $(seq "$sessions"); do slot "$i" & slot_pids+=($!); done

# Every open session answers through nginx (a few tries: a fault just cleared). A trip that
# ended meanwhile took its session with it: not lost.
check_sessions() {  # after which fault
  local f id token
  for f in "$out"/open-*; do
    [ -e "$f" ] || continue
    read -r id token < "$f" || continue
    local ok=0
    for _ in 1 2 3 4 5; do
      ctl get "$id" --token "$token" > /dev/null 2>&1 && { ok=1; break; }
      sleep 1
    done
    if [ $ok = 0 ] && grep -qs "^$id " "$f"; then echo "$id after $1" >> "$out/lost.log"; fi
  done
}
: > "$out/lost.log"

# RSS of each replica every 10 s.
(while before "$t_end"; do
  for r in r1 r2 r3; do  # By command line: restarts change the pid, and this is a subshell.
    p=$(pgrep -f "conav-server --config $out/$r.yaml" | head -n 1 || true)
    kb=$([ -n "$p" ] && awk '/^VmRSS/ {print $2}' "/proc/$p/status" 2> /dev/null || true)
    if [ -n "$kb" ]; then echo "$(now) $r $p $kb" >> "$out/rss.log"; fi
  done
  sleep 10
done) & slot_pids+=($!)

# The replica serving an open session (one drawn at random), so that a fault meets a drive;
# any replica when none answers.
serving_replica() {
  local f id token r=""
  f=$(ls "$out"/open-* 2> /dev/null | shuf -n 1 || true)
  if [ -n "$f" ] && read -r id token < "$f"; then
    r=$(ctl --json get "$id" --token "$token" 2> /dev/null |
        python3 -c 'import json, sys; print(json.load(sys.stdin).get("replica", ""))' 2> /dev/null || true)
  fi
  [[ $r =~ ^r[123]$ ]] && echo "$r" || echo "r$(( (RANDOM % 3) + 1 ))"
}

# The faults, in turn, one every fault_every seconds.
kinds=(kill_replica stop_replica kill_pg cut_link nginx_reload restart_all)
: > "$out/faults.log"
fault=0
sleep "$fault_every"
last_fault=$(awk -v t="$t_end" 'BEGIN { printf "%.6f", t - 10 }')  # Its effects seen.
while before "$last_fault"; do
  kind=${kinds[$((fault % ${#kinds[@]}))]}
  target=$(serving_replica)
  begin=$(stamp)
  case $kind in
    kill_replica)
      kill -KILL "${server_pid[$target]}" || true; wait "${server_pid[$target]}" 2> /dev/null || true
      sleep $(( (RANDOM % 4) + 2 )); end=$(stamp); start_replica "$target" ;;
    stop_replica)
      kill -STOP "${server_pid[$target]}" || true; sleep 3
      end=$(stamp); kill -CONT "${server_pid[$target]}" || true ;;
    kill_pg)  # The postmaster and its backends, as a crash would end them.
      target=pg
      pm=$(head -n 1 "$pg_dir/postmaster.pid")
      pkill -KILL -P "$pm" || true; kill -KILL "$pm" || true
      sleep 2; site_pg_start "$out" "$pg_port"; end=$(stamp) ;;
    cut_link)
      kill -STOP "${relay_pid[$target]}" || true; sleep 3
      end=$(stamp); kill -CONT "${relay_pid[$target]}" || true ;;
    nginx_reload) target=nginx; "${nginx_cmd[@]}" -s reload; end=$(stamp) ;;
    restart_all)
      target=all
      for r in r1 r2 r3; do kill -TERM "${server_pid[$r]}" || true; done
      for r in r1 r2 r3; do wait "${server_pid[$r]}" 2> /dev/null || true; done
      end=$(stamp); for r in r1 r2 r3; do start_replica "$r"; done ;;
  esac
  begin=$(steady_of "$begin") end=$(steady_of "$end")
  echo "$kind $target $begin $end" >> "$out/faults.log"
  echo "chaos_run: $(awk -v e="$end" -v t="$t_end" -v d="$duration" 'BEGIN { printf "%6.1f", e - t + d }') s: $kind $target"
  check_sessions "$kind-$fault"
  fault=$((fault + 1))
  rest=$(awk -v b="$begin" -v f="$fault_every" -v n="$(now)" 'BEGIN { r = b + f - n; printf "%.3f", (r > 0 ? r : 0) }')
  sleep "$rest"
done

# The trips under way finish (each is bounded by its station's 120 s).
for p in "${slot_pids[@]}"; do wait "$p" 2> /dev/null || true; done
slot_pids=()
python3 tests/chaos/chaos_check.py "$out" "$lease_s" "$pilot_timeout_s"
