#!/usr/bin/env bash
# The baselines bench (bench/baselines.mk):
#   tools/bench_baselines.sh TESTBED JOBS OUTDIR MAP.json...
# Runs every method (nspp, sda, roa, orca, whca) once on every map on Box2D, JOBS runs
# at a time, each run's summary in OUTDIR/<map>.<method>.txt, then prints one table per
# map: arrivals, Box2D contacts (robot-robot + robot-obstacle), ATL, MTL, makespan (the
# last arrival, or the time simulated when not all arrived), whether the run stopped
# early (nothing moved for 60 s), and each baseline's makespan against NSPP's.
set -u
tb=$1; jobs=$2; out=$3; shift 3
methods="nspp sda roa orca whca"
mkdir -p "$out"
for m in "$@"; do for me in $methods; do echo "$m $me"; done; done |
  xargs -P "$jobs" -n 2 sh -c 'n=$(basename "$1" .json); "$0" "$1" --method "$2" > "'"$out"'/$n.$2.txt" 2>&1; true' "$tb"
for m in "$@"; do
    n=$(basename "$m" .json)
    head -1 "$out/$n.nspp.txt" | sed 's/^/### /'
    printf '%-6s %8s %10s %9s %9s %11s  %s\n' method arrived contacts ATL_px MTL_px makespan_s "vs NSPP makespan"
    ref=""
    for me in $methods; do
        f="$out/$n.$me.txt"
        awk -v me="$me" -v ref="$ref" '
            /^fleet:/ { atl = $3; mtl = $6; mk = $9; arr = $12 }
            /^collisions:/ { rr = $3; ro = $5 }
            /stopped early/ { st = " (stalled)" }
            /^result:/ { done = 1 }
            END {
                if (!done) { printf "%-6s %s\n", me, "no result (see the run log)"; exit }
                split(arr, a, "/"); vs = "";
                if (me != "nspp" && ref != "") {
                    split(ref, r, " ");
                    if (a[1] == a[2] && r[2] == "all")
                        vs = sprintf("%+.1f %%", 100 * (mk - r[1]) / r[1]);
                    else
                        vs = "-";
                }
                printf "%-6s %8s %10s %9s %9s %11s  %s%s\n", me, arr, rr "+" ro, atl, mtl, mk, vs, st
            }' "$f"
        if [ "$me" = nspp ]; then
            ref=$(awk '/^fleet:/ { split($12, a, "/"); print $9, (a[1] == a[2] ? "all" : "some") }' "$f")
        fi
    done
    echo
done
echo "contacts: Box2D begin-contact events robot-robot + robot-obstacle (walls included);"
echo "vs NSPP makespan: (baseline - NSPP) / NSPP when both brought every robot in, negative = the baseline is faster."
