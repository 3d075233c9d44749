#!/usr/bin/env python3
"""Path priority vs moving priority (docs/paper.md#moving-priority): NSPP on Box2D with
"priority_mode" "path" and "moving" on the same seeded circle sweeps (ROA and ORCA beside
them) and on the paper's maps, one leg each, with the time-in-state breakdown.

usage: tools/bench_priority.py TESTBED JOBS OUTDIR CIRCLE8_SAMPLES CIRCLE16_SAMPLES MAP...
Prints one table; the scenario variants, sweeps and JSON go to OUTDIR."""
import json
import os
import subprocess
import sys

MODES = ("path", "moving")
TIS = ("driving", "rotating", "sector", "route", "yield", "give_way", "guard")


def variant(out, scenario, mode):
    """The scenario with nspp.priority_mode set, written under OUTDIR."""
    with open(scenario) as f:
        d = json.load(f)
    d.setdefault("nspp", {})["priority_mode"] = mode
    world = d.get("world", {})
    if "ros_map" in world:  # relative to the scenario file: make it relative to the copy
        world["ros_map"] = os.path.relpath(os.path.join(os.path.dirname(scenario), world["ros_map"]), out)
    p = os.path.join(out, "%s_%s.json" % (os.path.basename(scenario)[:-5], mode))
    with open(p, "w") as f:
        json.dump(d, f)
    return p


def tis_cols(t):
    return " ".join("%8s" % ("-" if t.get(k) is None else "%.2f" % t[k]) for k in TIS)


def sweep(tb, jobs, out, scenario, samples, mode, methods):
    d = os.path.join(out, "sweep_%s_%s" % (os.path.basename(scenario)[:-5], mode))
    cmd = [tb, variant(out, scenario, mode), "--sweep", "--samples", str(samples), "--seed", "2021", "--method",
           methods, "--jobs", str(jobs), "--no-pictures", "--quiet", "--out", d]
    if subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode != 0:
        sys.exit("bench_priority: %s failed" % " ".join(cmd))
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)["methods"]


def main():
    tb, jobs, out, s8, s16 = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
    maps = sys.argv[6:]
    os.makedirs(out, exist_ok=True)
    print("circle sweeps (seeded samples, seed 2021): mean over runs; time in state = mean s per robot")
    print("%-8s %-12s %5s %7s %7s %7s %7s %7s %6s %6s  %s" % ("map", "method", "runs", "ATL", "ATL max", "MTL",
                                                            "mk mean", "mk max", "coll", "fail", " ".join(
                                                                "%8s" % k for k in TIS)))
    for scenario, samples in (("maps/circle8.json", s8), ("maps/circle16.json", s16)):
        name = os.path.basename(scenario)[:-5]
        for mode in MODES:
            for m in sweep(tb, jobs, out, scenario, samples, mode, "nspp,roa,orca" if mode == "path" else "nspp"):
                label = "NSPP " + mode if m["method"] == "nspp" else m["method"].upper()
                print("%-8s %-12s %5d %7.1f %7.1f %7.1f %7.2f %7.2f %6d %6d  %s" % (
                    name, label, m["runs"], m["atl_px"]["mean"], m["atl_px"]["max"], m["mtl_px"]["mean"],
                    m["makespan_s"]["mean"], m["makespan_s"]["max"], m["runs_with_collisions"], m["failed"],
                    tis_cols(m["time_in_state_s"])))
    print()
    print("maps, one run each (fig9: its round trips): NSPP path vs moving")
    print("%-16s %-7s %9s %9s %9s %8s %3s  %s" % ("map", "mode", "ATL px", "MTL px", "makespan", "contacts", "ok",
                                                  " ".join("%8s" % k for k in TIS)))
    for scenario in maps:
        for mode in MODES:
            j = os.path.join(out, "%s_%s.result.json" % (os.path.basename(scenario)[:-5], mode))
            rc = subprocess.run([tb, variant(out, scenario, mode), "--quiet", "--json", j], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL).returncode
            if rc not in (0, 1):
                sys.exit("bench_priority: %s: exit %d" % (scenario, rc))
            with open(j) as f:
                r = json.load(f)
            c = r["collisions"]["robot_robot"] + r["collisions"]["robot_obstacle"]
            print("%-16s %-7s %9.1f %9.1f %9.2f %8d %3s  %s" % (os.path.basename(scenario)[:-5], mode, r["atl_px"],
                                                              r["mtl_px"], r["makespan_s"], c,
                                                              "yes" if r["ok"] else "no", tis_cols(r["time_in_state_s"])))


if __name__ == "__main__":
    main()
