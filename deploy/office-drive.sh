#!/usr/bin/env bash
# The whole system in a building, as the main job's last drive (deploy/demo.sh runs it; alone:
# `bash deploy/office-drive.sh` after a build into ./build). conav-server with the building
# settings (deploy/server-building.yaml), a session with the unicycle's look-ahead CBF
# (--cbf-model lookahead: the base turns, it cannot slide) on deploy/maps/office.yaml from the first
# room on the lower side (4, 2) out through its door, along the corridor past the column, and
# in through the door of the second room on the upper side to (12, 16); conav-sim-robot in that
# world (its laser casting on the grid, the grid on /map, /tf with odometry that drifts and a
# localizer that corrects it, and 5 m in, the robot kidnapped 0.7 m back: a relocalization);
# conav-robot on the pose from TF (--pose-source tf), sending TwistStamped, its laser's returns
# on the map's walls masked; conav-station with its simulated stylus. The server records the
# session; conav-ctl replay draws it (out/office.svg) and measures its clearance to the
# grid. Prints the time to the goal, the least clearance and the relocalizations handled; exits
# non-zero when the goal was not reached, a wall was touched, or no relocalization was told.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin
mkdir -p out
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds.xml"
start=4,2,1.5708
goal=12,16,1.5708
{ cat deploy/server-building.yaml; printf '\nrecording:\n  dir: out/office-recordings\n'; } \
  > out/office-server.yaml
rm -rf out/office-recordings && mkdir -p out/office-recordings
coproc OFFICE { exec "$bin/conav-server" --config out/office-server.yaml --listen 127.0.0.1:0 2> out/office-server.log; }
server_pid=$OFFICE_PID
pids=()
cleanup() { kill -TERM "${pids[@]}" "$server_pid" 2>/dev/null || true; }
trap cleanup EXIT
read -r line <&"${OFFICE[0]}"
address=${line##* }
ctl=("$bin/conav-ctl" --server "$address")
session_json=$("${ctl[@]}" --json create-session --map deploy/maps/office.yaml --start "$start" \
  --goal "$goal" --cbf-model lookahead --turn-toward-safe-velocity --record)
session_id=$(sed -E 's/.*"session_id":"([^"]+)".*/\1/' <<<"$session_json")
token=$(sed -E 's/.*"token":"([^"]+)".*/\1/' <<<"$session_json")
"$bin/conav-sim-robot" --world deploy/maps/office.yaml --odom-origin "$start" --publish-tf \
  --odom-drift 0.03 --odom-drift-rad 0.02 --kidnap-after-m 5 --cmd-vel-type twist-stamped \
  > out/office-sim-robot.log &
pids+=($!)
"$bin/conav-robot" --server "$address" --session "$session_id" --token "$token" --base dds \
  --pose-source tf --cmd-vel-type twist-stamped --scan-topic /scan > out/office-robot.log &
robot_pid=$!
pids+=("$robot_pid")
status=0
timeout 180 "$bin/conav-station" --server "$address" --session "$session_id" --token "$token" \
  --exit-at-goal > out/office-station.log || status=$?
kill -TERM "${pids[@]}" 2>/dev/null || true
wait "${pids[@]}" 2>/dev/null || true
kill -INT "$server_pid"
wait "$server_pid" || true
trap - EXIT
grep -h "kidnapped\|true pose" out/office-sim-robot.log | sed 's/^/   /'
grep -h "relocalized\|laser:" out/office-robot.log | sed 's/^/   /'
tail -3 out/office-station.log | sed 's/^/   /'
summary=$("$bin/conav-ctl" --json replay "out/office-recordings/$session_id.mcap" --svg out/office.svg)
"$bin/conav-ctl" replay "out/office-recordings/$session_id.mcap" | head -9 | sed 's/^/   /'
clearance=$(sed -nE 's/.*"min_clearance_m": *([-0-9.e]+).*/\1/p' <<<"$summary")
edge=$(awk -v c="${clearance:--1}" 'BEGIN { printf "%.3f", c - 0.2 }')  # The robot's radius.
relocalized=$(grep -c "conav-robot: relocalized" out/office-robot.log || true)
echo "   office drive: station exit $status; least clearance of the robot's edge (0.2 m) to a"
echo "   wall cell $edge m; relocalizations told $relocalized; figure out/office.svg"
[ "$status" = 0 ] || { echo "FAILED: the office drive did not reach its goal" >&2; exit 1; }
awk -v e="$edge" 'BEGIN { exit !(e > 0) }' || { echo "FAILED: the office drive touched a wall" >&2; exit 1; }
[ "$relocalized" -ge 1 ] || { echo "FAILED: no relocalization was told" >&2; exit 1; }
