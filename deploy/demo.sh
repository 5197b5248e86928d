#!/usr/bin/env bash
# The main job on the built-in defaults, after a build into ./build:
#  1. conav-server on a free loopback port, as a site would run it: TLS with a throwaway CA
#     made now (deploy/make-test-pki.sh) and an operator API key made now (out/pki); then
#     conav-mock driving 4 sessions to the goal
#     through it (virtual pilots and simulated robots on the real gRPC API); then the whole
#     system as processes: conav-sim-robot + conav-robot over Cyclone DDS, conav-sim-haptic +
#     conav-station over UDP, driving one more session to the goal (figure: out/system.svg),
#     the simulated robot's camera on the pilot's screen (its URL printed: open it in a
#     browser while the drive runs) and on the operator page.
#     The server keeps its sessions in a SQLite store (out/sessions.db) and is SIGKILLed in
#     the middle of that drive and started again: the robot and the station reconnect to the
#     same session and drive on. The server serves its operator page on a free loopback port
#     (printed) and records that session (out/recordings/*.mcap); conav-ctl replay summarises
#     and draws each recording;
#  2. the whole system in a building (deploy/office-drive.sh): from room to room of
#     deploy/maps/office.yaml through its doors on the pose TF gives, with TwistStamped, the
#     laser casting on the grid and a relocalization on the way (figure: out/office.svg);
#  3. the seed's simulation study both ways: RRT* + CLF only (eq. 11) and RRT* + CLF + CBF
#     (eq. 9), and one trial drawn like the seed's Fig. 5.
# --station-delay-ms D runs the station's link to the server through conav-relay with D ms
# one-way delay each way (and D/5 ms jitter): a station far from the server.
# Figures and per-trial results go to ./out. Exits non-zero when a mock session missed the
# goal or collided, when a whole-system drive missed its goal (or, in the office, touched a
# wall), or when the seed's method (clf-cbf) had a collision in the study.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin
mkdir -p out
trials=${CONAV_DEMO_TRIALS:-50}
station_delay_ms=""
while [ $# -gt 0 ]; do
  case "$1" in
    --station-delay-ms)
      station_delay_ms=${2:?--station-delay-ms needs a number of milliseconds}
      [[ "$station_delay_ms" =~ ^[0-9]+$ ]] || { echo "demo.sh: --station-delay-ms takes whole milliseconds, not '$station_delay_ms'" >&2; exit 2; }
      shift 2 ;;
    *) echo "demo.sh: unknown argument '$1' (known: --station-delay-ms D)" >&2; exit 2 ;;
  esac
done

echo "== conav-server over TLS with API keys (a throwaway CA and key, made now), and conav-mock =="
bash deploy/make-test-pki.sh out/pki
CONAV_API_KEY=$(openssl rand -hex 32)
export CONAV_API_KEY  # The clients read it; it stays off their command lines.
echo "demo operator $CONAV_API_KEY" > out/pki/api-keys
cat > out/pki/server.yaml <<YAML
metrics_listen: ""
tls:
  cert: out/pki/server.pem
  key: out/pki/server.key
auth:
  api_keys_file: out/pki/api-keys
store: sqlite://out/sessions.db
http_listen: 127.0.0.1:0
recording:
  dir: out/recordings
YAML
rm -f out/sessions.db out/sessions.db-wal out/sessions.db-shm  # A fresh store for the demo.
rm -rf out/recordings && mkdir -p out/recordings
tls=(--tls-ca out/pki/ca.pem)
coproc SERVER { exec "$bin/conav-server" --config out/pki/server.yaml --listen 127.0.0.1:0; }
server_pid=$SERVER_PID
trap 'kill -INT "$server_pid" 2>/dev/null || true' EXIT
read -r line <&"${SERVER[0]}"
echo "$line"
address=${line##* }
read -r page_line <&"${SERVER[0]}"
echo "$page_line (open it with: ${page_line##* }#session=ID&token=WATCH_TOKEN)"
mock_status=0
"$bin/conav-mock" --server "$address" "${tls[@]}" --sessions 4 --svg out/mock.svg || mock_status=$?

echo
echo "== The whole system as separate processes on loopback: conav-sim-robot and"
echo "   conav-robot over Cyclone DDS (ROS 2 /odom, /cmd_vel, /scan and the camera);"
echo "   conav-sim-haptic and conav-station over UDP; all through conav-server's gRPC API =="
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds.xml"
session_json=$("$bin/conav-ctl" --server "$address" "${tls[@]}" --json create-session --turn-toward-safe-velocity --record)
session_id=$(sed -E 's/.*"session_id":"([^"]+)".*/\1/' <<<"$session_json")
token=$(sed -E 's/.*"token":"([^"]+)".*/\1/' <<<"$session_json")
watch_token=$(sed -E 's/.*"watch_token":"([^"]+)".*/\1/' <<<"$session_json")
"$bin/conav-ctl" --server "$address" "${tls[@]}" watch "$session_id" --token "$watch_token" --until-goal \
  --svg out/system.svg > /dev/null &
watch_pid=$!
camera_topic=/camera/image_raw/compressed
"$bin/conav-sim-robot" --scenario default --camera-topic "$camera_topic" > out/sim-robot.log &
sim_robot_pid=$!
"$bin/conav-robot" --server "$address" "${tls[@]}" --session "$session_id" --token "$token" --base dds \
  --camera-topic "$camera_topic" > out/robot.log &
robot_pid=$!
station_server=$address
relay_pid=""
if [ -n "$station_delay_ms" ]; then
  echo "   (the station's link through conav-relay: $station_delay_ms ms each way, +-$((station_delay_ms / 5)) ms jitter)"
  "$bin/conav-relay" --target "$address" --delay-ms "$station_delay_ms" \
    --jitter-ms "$((station_delay_ms / 5))" > out/relay.log &
  relay_pid=$!
  station_server=""
  for _ in $(seq 100); do  # The relay says where it listens.
    station_server=$(sed -nE 's/^conav-relay: listening on (.+)$/\1/p' out/relay.log)
    [ -n "$station_server" ] && break
    sleep 0.05
  done
  [ -n "$station_server" ] || { echo "FAILED: conav-relay did not start" >&2; exit 1; }
fi
timeout 90 "$bin/conav-station" --server "$station_server" "${tls[@]}" --session "$session_id" --token "$token" \
  --device udp --udp-listen 127.0.0.1:0 --screen-listen 127.0.0.1:0 --exit-at-goal > out/station.log &
station_pid=$!
udp_port=""
for _ in $(seq 100); do  # The station says which UDP port it took.
  udp_port=$(sed -nE 's/^conav-station: udp listening on ([0-9]+)$/\1/p' out/station.log)
  [ -n "$udp_port" ] && break
  sleep 0.05
done
for _ in $(seq 100); do  # Then where the pilot's screen is: the robot's camera, in a browser.
  grep -q "pilot's screen on" out/station.log && break
  sleep 0.05
done
grep -h "pilot's screen on" out/station.log | sed 's/^/   /' 
"$bin/conav-sim-haptic" --station "127.0.0.1:$udp_port" > out/sim-haptic.log &
haptic_pid=$!
# Mid-drive (a third of the way), the server dies as in a crash, and a new one starts on the
# same store and address: the clients find the same session again.
for _ in $(seq 300); do
  x=$("$bin/conav-ctl" --server "$address" "${tls[@]}" --json get "$session_id" --token "$watch_token" \
      | sed -nE 's/.*"robot_pose":\{"x_m":([-0-9.e]+).*/\1/p')
  awk -v x="${x:-0}" 'BEGIN { exit !(x > 3.5) }' && break
  sleep 0.1
done
echo "   robot at x = ${x:-?} m: SIGKILL conav-server, start it again on out/sessions.db"
"$bin/conav-ctl" --server "$address" "${tls[@]}" get "$session_id" --token "$watch_token" | head -4
kill -KILL "$server_pid"
wait "$server_pid" 2>/dev/null || true
"$bin/conav-server" --config out/pki/server.yaml --listen "$address" > out/server-restarted.log 2>&1 &
server_pid=$!
for _ in $(seq 100); do
  grep -q "listening on" out/server-restarted.log && break
  sleep 0.05
done
grep -h "listening on\|taken up" out/server-restarted.log | sed 's/^/   /'
system_status=0
wait "$station_pid" || system_status=$?
cat out/station.log
"$bin/conav-ctl" --server "$address" "${tls[@]}" get "$session_id" --token "$watch_token"
kill -TERM "$haptic_pid" "$robot_pid" 2>/dev/null || true
wait "$haptic_pid" "$robot_pid" || true
kill -TERM "$sim_robot_pid" 2>/dev/null || true
wait "$sim_robot_pid" || true
wait "$watch_pid" || true
grep -h "conav-robot: odometry" out/robot.log || true
if [ -n "$relay_pid" ]; then kill -TERM "$relay_pid" 2>/dev/null || true; wait "$relay_pid" || true; fi
kill -INT "$server_pid"
wait "$server_pid" || true
trap - EXIT

echo
echo "== The recordings of that session (MCAP): the first server's, cut by the SIGKILL, and the"
echo "   restarted server's, closed at its exit =="
for f in out/recordings/"$session_id"*.mcap; do
  echo "-- $f"
  "$bin/conav-ctl" replay "$f" --svg "${f%.mcap}.svg" --plots-svg "${f%.mcap}-plots.svg" | head -9
done

echo
echo "== The whole system in a building: deploy/maps/office.yaml from room to room through its"
echo "   doors; the pose from TF (drifting odometry, a localizer, one relocalization), TwistStamped"
echo "   to the base, the laser casting on the grid (deploy/office-drive.sh) =="
office_status=0
bash deploy/office-drive.sh || office_status=$?

echo
echo "== The seed's study, RRT* + CLF only (eq. 11): the baseline =="
"$bin/conav-sim" study --mode clf --trials "$trials" --seed 1 --trials-out out/study-clf.jsonl

echo
echo "== The seed's study, RRT* + CLF + CBF (eq. 9): the method =="
"$bin/conav-sim" study --mode clf-cbf --trials "$trials" --seed 1 \
  --trials-out out/study-clf-cbf.jsonl | tee out/study-clf-cbf.txt
collisions=$(awk '$1 == "collisions" {print $2}' out/study-clf-cbf.txt)

echo
echo "== One trial, drawn like the seed's Fig. 5 =="
"$bin/conav-sim" trial --seed 1 --mode clf-cbf --svg out/trial.svg || true

echo
echo "Figures: out/mock.svg, out/system.svg, out/office.svg, out/trial.svg, out/recordings/*.svg; per-trial"
echo "results: out/study-*.jsonl; recordings: out/recordings/*.mcap"
if [ "$mock_status" != "0" ]; then
  echo "FAILED: a mock session missed the goal or collided" >&2
  exit 1
fi
if [ "$system_status" != "0" ]; then
  echo "FAILED: the whole system (DDS robot, UDP station) did not reach the goal" >&2
  exit 1
fi
if [ "$office_status" != "0" ]; then
  echo "FAILED: the whole system in the office did not reach its goal clear of the walls" >&2
  exit 1
fi
if [ "$collisions" != "0" ]; then
  echo "FAILED: the CBF method collided in $collisions trial(s)" >&2
  exit 1
fi
