#!/usr/bin/env bash
# Server memory with many sessions on one large grid map: the distance field is built once per
# map and shared by every session and tree on it. Starts conav-server on a free loopback port
# (its own store in a temporary folder), uploads a 2,000 x 2,000-cell building (drawn here: a
# wall grid with doors every 10 m), then creates SESSIONS (16) sessions on it, waits for
# their trees, and prints the server's RSS after start, after the upload, and with the
# sessions; then as many sessions more, each on its own upload of the same file (a map, and a
# field, each), for comparison. Stops the server at the end. Run after a build:
#   bash tests/benchmarks/grid_sessions_rss.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
sessions=${SESSIONS:-16}
bin=build/bin
[ -x "$bin/conav-server" ] || { echo "grid_sessions_rss: build first (README)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'kill "$server" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$dir"' EXIT
python3 - "$dir" <<'PY'
import sys
d = sys.argv[1]
w = h = 2000
rows = []
for y in range(h):
    row = bytearray([254]) * w
    for x in range(0, w, 200):  # A wall every 10 m, a 1.5 m door in each 10 m of it.
        if y % 200 > 30:
            row[x] = 0
    if y % 200 == 0:
        for x in range(w):
            if x % 200 > 30:
                row[x] = 0
    rows.append(bytes(row))
with open(f"{d}/big.pgm", "wb") as f:
    f.write(b"P5\n%d %d\n255\n" % (w, h))
    f.write(b"".join(rows))
with open(f"{d}/big.yaml", "w") as f:
    f.write("name: big\nimage: big.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
            "start: [5.2, 5.2, 0]\ngoal: [14.6, 4.6, 0]\n")
PY
"$bin/conav-server" --listen 127.0.0.1:0 --metrics-listen off --store "sqlite://$dir/s.db" \
  > "$dir/server.out" 2> "$dir/server.err" &
server=$!
for _ in $(seq 100); do grep -q "listening on" "$dir/server.out" 2>/dev/null && break; sleep 0.1; done
address=$(grep -oE "listening on [0-9.:]+" "$dir/server.out" | head -n1 | cut -d' ' -f3)
rss() { awk '/VmRSS/ {printf "%.1f", $2 / 1024}' "/proc/$server/status"; }
ctl() { "$bin/conav-ctl" --server "$address" "$@"; }
wait_ready() {
  for _ in $(seq 600); do
    ctl list | grep -q planning || return 0
    sleep 0.1
  done
}
echo "grid_sessions_rss: server at start: $(rss) MB"
id=$(ctl upload-map "$dir/big.yaml")
echo "grid_sessions_rss: after uploading a 2,000 x 2,000 map: $(rss) MB"
for i in $(seq "$sessions"); do
  ctl create-session --map-id "$id" --start 5.2,5.2,0 --goal 14.6,4.6,0 --seed "$i" \
    --nodes 2000 > /dev/null
done
wait_ready
echo "grid_sessions_rss: $sessions sessions on that one map: $(rss) MB"
for i in $(seq "$sessions"); do
  ctl create-session --map "$dir/big.yaml" --seed "$i" --nodes 2000 > /dev/null  # A copy each.
done
wait_ready
echo "grid_sessions_rss: and $sessions more, each on its own upload of the same file: $(rss) MB"
