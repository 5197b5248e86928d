#!/usr/bin/env python3
"""The chaos run's invariants, checked on the logs tests/chaos/chaos_run.sh collected.

Usage: chaos_check.py OUT_DIR LEASE_S PILOT_TIMEOUT_S

Reads OUT_DIR/faults.log (one line per fault: kind target begin_s end_s, this machine's
steady clock), OUT_DIR/trips.log (slot id begin_s end_s outcome), OUT_DIR/drive-*.jsonl
(conav-robot --drive-log: t_s, speed_mps, yaw_rate_radps, pilot_stamp_s, held, replica),
OUT_DIR/lost.log (sessions a check after a fault could not get) and OUT_DIR/rss.log
(t_s replica pid rss_kb). Prints the table and exits 1 when any invariant was violated.
"""
import collections
import glob
import json
import os
import sys

# Faults that take a replica's guidance away from the sessions it serves.
TAKES_GUIDANCE = {"kill_replica", "stop_replica", "cut_link", "restart_all", "kill_pg"}
ON_ALL = {"restart_all", "kill_pg"}  # Every replica's sessions.
RESUME_S = 2.0  # The robot moves again within this of the fault clearing.
LATE_S = 0.3  # The command on its way and the robot's CPU, on top of the lease or timeout.


def read_lines(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [line.split() for line in f if line.strip()]


def percentile(values, p):
    if not values:
        return float("nan")
    values = sorted(values)
    return values[min(len(values) - 1, int(p * len(values)))]


def main():
    out, lease_s, pilot_timeout_s = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    faults = [(k, target, float(b), float(e)) for k, target, b, e in read_lines(out + "/faults.log")]
    trips = read_lines(out + "/trips.log")
    violations = collections.Counter()
    examples = collections.defaultdict(list)

    def violate(name, example):
        violations[name] += 1
        if len(examples[name]) < 3:
            examples[name].append(example)

    # Every trip reached the goal (the station exits 0 at the goal; anything else counts).
    for slot, sid, begin, end, outcome in trips:
        if outcome != "goal":
            violate("every trip reaches the goal", f"{sid} {outcome} after {float(end) - float(begin):.1f} s")
    # No session lost: the checks after each fault (chaos_run.sh) found every open session.
    for line in read_lines(out + "/lost.log"):
        violate("no session lost", " ".join(line))

    stop_times = collections.defaultdict(list)
    resume_times = collections.defaultdict(list)
    for path in sorted(glob.glob(out + "/drive-*.jsonl")):
        log = []
        with open(path) as f:
            for line in f:
                try:
                    log.append(json.loads(line))
                except json.JSONDecodeError:
                    pass  # The robot was killed mid-line at the end of its trip.
        if not log:
            continue
        first, last = log[0]["t_s"], log[-1]["t_s"]

        def moving(d):
            return abs(d["speed_mps"]) > 1e-9 or abs(d["yaw_rate_radps"]) > 1e-9

        for d in log:
            # Never a moving command with guidance older than the pilot timeout.
            if moving(d) and d["pilot_stamp_s"] > 0 and d["t_s"] - d["pilot_stamp_s"] > pilot_timeout_s + LATE_S:
                violate("no moving command on old guidance",
                        f"{os.path.basename(path)} t={d['t_s']:.3f} age {d['t_s'] - d['pilot_stamp_s']:.3f} s")
        for kind, target, begin, end in faults:
            if kind not in TAKES_GUIDANCE or begin < first or begin > last:
                continue
            before = [d for d in log if d["t_s"] < begin]
            if not before or not moving(before[-1]):
                continue  # Not driving when the fault came.
            serving = before[-1]["replica"]
            if kind not in ON_ALL and serving != target:
                continue  # The fault was on another replica.
            # At zero twist within lease_s + LATE_S: nothing moving from that replica past it
            # while the fault lasts (a restarted replica is a new lease period).
            moving_from = [d["t_s"] for d in log if begin <= d["t_s"] < end and moving(d)
                           and d["replica"] == serving]
            stopped = (max(moving_from) if moving_from else begin) - begin
            stop_times[kind].append(stopped)
            if stopped > lease_s + LATE_S:
                violate("zero twist within lease_s + 300 ms",
                        f"{os.path.basename(path)} {kind} {target}: moving {stopped:.3f} s after it")
            # Moving again within RESUME_S of the fault clearing, unless the trip ended first.
            after = [d["t_s"] for d in log if d["t_s"] >= end and moving(d)]
            if last < end + RESUME_S:
                continue
            resumed = (after[0] - end) if after else float("inf")
            resume_times[kind].append(resumed)
            if resumed > RESUME_S:
                violate("moving again within 2 s",
                        f"{os.path.basename(path)} {kind} {target}: {resumed:.3f} s after it cleared")

    # RSS flat: each replica process's largest sample after its first minute within 10 % of
    # its sample at one minute.
    rss = collections.defaultdict(list)
    for t, replica, pid, kb in read_lines(out + "/rss.log"):
        rss[(replica, pid)].append((float(t), int(kb)))
    rss_rows = []
    for (replica, pid), samples in sorted(rss.items()):
        t0 = samples[0][0]
        later = [kb for t, kb in samples if t - t0 >= 60]
        if len(later) < 2:
            continue
        base, peak = later[0], max(later)
        rss_rows.append(f"{replica} (pid {pid}): {base / 1024:.1f} -> {peak / 1024:.1f} MB")
        if peak > 1.1 * base:
            violate("RSS flat", rss_rows[-1])

    by_kind = collections.Counter(k for k, _, _, _ in faults)
    print("faults: " + (", ".join(f"{k} {n}" for k, n in sorted(by_kind.items())) or "none"))
    print(f"trips: {len(trips)}, at the goal {sum(1 for t in trips if t[4] == 'goal')}")
    print("| invariant | violations |")
    print("|---|---|")
    for name in ["no session lost", "zero twist within lease_s + 300 ms",
                 "moving again within 2 s", "no moving command on old guidance",
                 "every trip reaches the goal", "RSS flat"]:
        print(f"| {name} | {violations[name]} |")
    print("| fault | zero twist p50 / max (s) | moving again p50 / max (s) |")
    print("|---|---|---|")
    for kind in sorted(set(stop_times) | set(resume_times)):
        s, r = stop_times[kind], resume_times[kind]
        print(f"| {kind} | {percentile(s, 0.5):.3f} / {max(s, default=float('nan')):.3f} "
              f"| {percentile(r, 0.5):.3f} / {max(r, default=float('nan')):.3f} |")
    for row in rss_rows:
        print("rss " + row)
    for name, lines in examples.items():
        for line in lines:
            print(f"violation ({name}): {line}")
    return 1 if sum(violations.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
