#!/usr/bin/env python3
"""The mover maps over fault seeds (docs/faults.md#measured): every mover map under F1 and
F2, fault seeds FIRST..LAST, NSPP on Box2D.

usage: tools/bench_movers.py TESTBED JOBS OUTDIR FIRST LAST [--contacts] MAP...
Prints one row per map and fault set: runs with a contact (Box2D begin-contacts, robot-mover
and robot-robot), contacts in all, runs with every robot in, mean and worst makespan.
--contacts also lists every contact: the run, the robot, what it touched and the wait it
was in then (from the run's event log). Runs, their JSON and event logs go to OUTDIR.
Exit 1 when a run could not start."""
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

F1 = "pose_noise_px=3,heading_noise_rad=0.01,pose_latency_s=0.04,latency_s=0.1,loss=0.1,wheel_gain=0.1,wheel_noise=0.05"
F2 = "pose_noise_px=6,heading_noise_rad=0.03,latency_s=0.25,loss=0.3"
FAULTS = [("F1", F1), ("F2", F2)]


def run(tb, out, scenario, label, faults, seed):
    stem = "%s_%s_s%d" % (os.path.basename(scenario)[:-5], label, seed)
    j, ev = os.path.join(out, stem + ".json"), os.path.join(out, stem + ".jsonl")
    cmd = [tb, scenario, "--quiet", "--json", j, "--events", ev, "--faults", "seed=%d,%s" % (seed, faults)]
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    if rc not in (0, 1):
        return None
    with open(j) as f:
        r = json.load(f)
    with open(ev) as f:
        r["_events"] = [json.loads(line) for line in f if line.strip()]
    return r


def contact_list(r):
    """(t, robot, with, other, wait cause or 'moving') for every contact_begin."""
    waiting = {}
    rows = []
    for e in r["_events"]:
        if e["event"] == "wait_begin":
            waiting[e["robot"]] = "%s on %s" % (e["cause"], e["on"])
        elif e["event"] == "wait_end":
            waiting.pop(e["robot"], None)
        elif e["event"] == "contact_begin":
            rows.append((e["t"], e["robot"], e["with"], e["other"], waiting.get(e["robot"], "moving")))
    return rows


def main():
    args = [a for a in sys.argv[1:] if a != "--contacts"]
    detail = len(args) != len(sys.argv) - 1
    tb, jobs, out, first, last = args[0], int(args[1]), args[2], int(args[3]), int(args[4])
    maps = args[5:]
    os.makedirs(out, exist_ok=True)
    seeds = list(range(first, last + 1))
    tasks = [(m, lab, fl, s) for m in maps for lab, fl in FAULTS for s in seeds]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
        res = list(ex.map(lambda t: run(tb, out, *t), tasks))
    results = dict(zip(tasks, res))
    print("F1 = %s" % F1)
    print("F2 = %s" % F2)
    print("fault seeds %d-%d; NSPP on Box2D; contacts = Box2D begin-contacts (robot-mover + robot-robot +" % (first, last))
    print("robot-obstacle); all in = runs with every robot arrived; makespan over the runs\n")
    print("%-14s %-6s %5s %13s %9s %7s %8s %16s" % ("map", "faults", "runs", "with contact", "contacts",
                                                   "movers", "all in", "makespan mean/max"))
    failed = False
    tot_runs = tot_bad = tot_in = 0
    listing = []
    for m in maps:
        for lab, fl in FAULTS:
            rs = [(s, results[(m, lab, fl, s)]) for s in seeds]
            if any(r is None for _, r in rs):
                failed = True
                print("%-14s %-6s (a run did not start)" % (os.path.basename(m)[:-5], lab))
                continue
            c = [r["collisions"] for _, r in rs]
            n_c = [x["robot_robot"] + x["robot_obstacle"] for x in c]
            bad = sum(1 for x in n_c if x > 0)
            allin = sum(1 for _, r in rs if r["arrived"] == len(r["robots"]))
            ms = [r["makespan_s"] for _, r in rs]
            tot_runs += len(rs)
            tot_bad += bad
            tot_in += allin
            print("%-14s %-6s %5d %13d %9d %7d %8s %16s" % (
                os.path.basename(m)[:-5], lab, len(rs), bad, sum(n_c), sum(x["robot_moving"] for x in c),
                "%d/%d" % (allin, len(rs)), "%.1f / %.1f s" % (sum(ms) / len(ms), max(ms))))
            for s, r in rs:
                for row in contact_list(r):
                    listing.append((os.path.basename(m)[:-5], lab, s) + row)
    print("\nall: %d of %d runs with a contact, %d of %d with every robot in" % (tot_bad, tot_runs, tot_in, tot_runs))
    if detail and listing:
        print("\ncontacts (contact_begin events; the robot's wait then, or moving):")
        print("%-14s %-6s %4s %8s %5s %-8s %5s  %s" % ("map", "faults", "seed", "t s", "robot", "with", "other", "state"))
        for row in listing:
            print("%-14s %-6s %4d %8.3f %5d %-8s %5s  %s" % row)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
