#!/usr/bin/env python3
"""The fault matrix (docs/faults.md): NSPP on Box2D without faults, under F1 and F2, with
stalled robots and with movers, on circle sweeps (seeded samples) and on every map.

usage: tools/bench_faults.py TESTBED JOBS OUTDIR CIRCLE8_SAMPLES MAP...
Prints one table; runs and their JSON go to OUTDIR. Exit 1 when a run could not start."""
import csv
import json
import os
import subprocess
import sys
import time

F1 = "pose_noise_px=3,heading_noise_rad=0.01,pose_latency_s=0.04,latency_s=0.1,loss=0.1,wheel_gain=0.1,wheel_noise=0.05"
F2 = "pose_noise_px=6,heading_noise_rad=0.03,latency_s=0.25,loss=0.3"
FAULTS = [("none", None), ("F1", F1), ("F2", F2)]


def sweep(tb, jobs, out, scenario, samples, faults):
    d = os.path.join(out, "sweep_%s_%s" % (os.path.basename(scenario)[:-5], faults[0]))
    cmd = [tb, scenario, "--sweep", "--samples", str(samples), "--method", "nspp", "--jobs", str(jobs),
           "--no-pictures", "--quiet", "--out", d]
    if faults[1]:
        cmd += ["--faults", "seed=1," + faults[1]]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rows = {}
    with open(os.path.join(d, "runs.csv")) as f:
        for r in csv.DictReader(f):
            rows[r["config"]] = r
    return rows


def single(tb, out, scenario, faults, label):
    j = os.path.join(out, "%s_%s.json" % (os.path.basename(scenario)[:-5], label))
    cmd = [tb, scenario, "--quiet", "--json", j]
    if faults:
        cmd += ["--faults", faults]
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    if rc not in (0, 1):
        return None
    with open(j) as f:
        return json.load(f)


def contacts(r):
    c = r["collisions"]
    return c["robot_robot"] + c["robot_obstacle"]


def main():
    tb, jobs, out, samples = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
    maps = sys.argv[5:]
    os.makedirs(out, exist_ok=True)
    t0 = time.time()
    print("F1 = %s" % F1)
    print("F2 = %s" % F2)
    print("seed 1; every run NSPP on Box2D; contacts = Box2D begin-contacts (robot-robot + robot-obstacle,")
    print("movers included); slower = makespan / the same run without faults (mean, max over the runs)\n")
    print("%-22s %-6s %5s %9s %8s %16s %14s" % ("circle sweep", "faults", "runs", "contacts", "arrived", "makespan s mean", "slower mean/max"))
    for scen, n in (("maps/circle8.json", samples), ("maps/circle16.json", max(2, samples // 8)),
                    ("maps/circle32.json", max(1, samples // 20))):
        base = None
        for fl in FAULTS:
            rows = sweep(tb, jobs, out, scen, n, fl)
            if base is None:
                base = rows
            bad = sum(1 for r in rows.values() if int(r["robot_robot"]) + int(r["robot_obstacle"]) > 0)
            arrived = sum(1 for r in rows.values() if r["arrived"] == r["robots"])
            ms = [float(r["makespan_s"]) for r in rows.values()]
            ratios = [float(r["makespan_s"]) / float(base[c]["makespan_s"]) for c, r in rows.items()
                      if c in base and float(base[c]["makespan_s"]) > 0]
            print("%-22s %-6s %5d %9s %8s %16.2f %14s" % (
                "%s (%d)" % (os.path.basename(scen)[:-5], n), fl[0], len(rows), "%d runs" % bad,
                "%d/%d" % (arrived, len(rows)), sum(ms) / max(1, len(ms)),
                "%.2f / %.2f" % (sum(ratios) / len(ratios), max(ratios)) if ratios else "-"))
    print("\n%-18s %-6s %9s %8s %11s %8s %6s %6s %9s" % ("map", "faults", "contacts", "arrived", "makespan s",
                                                         "slower", "guard", "lost", "arrive_px"))
    for m in maps:
        base = None
        for label, fl in FAULTS:
            r = single(tb, out, m, ("seed=1," + fl) if fl else None, label)
            if r is None:
                print("%-18s %-6s (did not run)" % (os.path.basename(m)[:-5], label))
                continue
            if base is None:
                base = r
            guard = sum(x.get("guard_stops", 0) for x in r["robots"])
            lost = sum(x.get("lost_peers", 0) for x in r["robots"])
            err = max([x.get("arrive_error_px") or 0.0 for x in r["robots"]] + [0.0])
            print("%-18s %-6s %9d %8s %11.2f %8.2f %6d %6d %9.1f" % (
                os.path.basename(m)[:-5], label, contacts(r), "%d/%d" % (r["arrived"], len(r["robots"])),
                r["makespan_s"], r["makespan_s"] / base["makespan_s"] if base["makespan_s"] > 0 else 0.0, guard, lost, err))
    print("\nstalled robot (circle8, file order, stops at 2.0 s; F1 otherwise):")
    print("%-24s %9s %8s %11s %6s" % ("stalled", "contacts", "arrived", "makespan s", "lost"))
    for who, prio in (("highest (1)", 1), ("middle of a crossing (4)", 4), ("lowest (8)", 8)):
        r = single(tb, out, "maps/circle8.json", "seed=1,%s,stall=%d@2.0" % (F1, prio), "stall%d" % prio)
        lost = sum(x.get("lost_peers", 0) for x in r["robots"])
        print("%-24s %9d %8s %11.2f %6d" % (who, contacts(r), "%d/%d" % (r["arrived"], len(r["robots"])),
                                            r["makespan_s"], lost))
    print("\nwall %.0f s" % (time.time() - t0))


if __name__ == "__main__":
    main()
