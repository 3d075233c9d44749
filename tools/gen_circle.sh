#!/usr/bin/env bash
# Generate a circle benchmark scaled to N robots (docs/scale.md#circle-128):
#   tools/gen_circle.sh N [WINDOW] > maps/circleN.json
# N robots (radius 20, 100 px/s) equally spaced on a circle, robot k at P_k (angle
# (k-1) * 360/N degrees from +x, towards +y), each going to the antipodal point and facing
# it, as in maps/circle32.json: the circle's radius keeps circle32's spacing along it
# (169 px between neighbours, radius 860 at N = 32), in a circular world 140 px wider
# than the circle on every side; grid cell 4 px. WINDOW (px, default 0: the paper's full
# diagram) becomes "nspp": {"window": WINDOW}. Worlds above 2 000 px need
# build/testbed-warehouse (grid cells), N above 32 a build with NSPP_MAX_ROBOTS >= N.
# Exit 2 with one line on stderr for bad arguments.
set -u
if [ $# -ne 1 ] && [ $# -ne 2 ]; then
    echo "usage: $0 N [WINDOW]" >&2; exit 2
fi
n=$1; window=${2:-0}
case "$n$window" in *[!0-9]*|'') echo "$0: N and WINDOW are non-negative integers" >&2; exit 2 ;; esac
if [ "$n" -lt 2 ] || [ "$n" -gt 4096 ]; then
    echo "$0: N $n: expected 2 ... 4096" >&2; exit 2
fi
awk -v N="$n" -v W="$window" '
BEGIN {
    PI = atan2(0, -1)
    R = int(N * 860 / 32 + 0.5); if (R < 260) R = 260
    S = 2 * (R + 140); c = S / 2
    printf "{\n  \"$comment\": \"tools/gen_circle.sh %d %d: %d robots on P1..P%d of a radius-%d circle in a %dx%d circular world, each going to the antipodal point, facing it.\",\n", N, W, N, N, R, S, S
    printf "  \"name\": \"circle%d\",\n  \"world\": {\"width\": %d, \"height\": %d, \"shape\": \"circle\"},\n", N, S, S
    printf "  \"tick\": 0.038,\n  \"steps\": 40000,\n  \"robots\": [\n"
    for (k = 0; k < N; k++) {
        a = 2 * PI * k / N
        sx = c + R * cos(a); sy = c + R * sin(a); gx = c - R * cos(a); gy = c - R * sin(a)
        h = k * 360.0 / N + 180; if (h >= 360) h -= 360
        printf "    {\"priority\": %d, \"radius\": 20, \"start\": [%.1f, %.1f], \"goal\": [%.1f, %.1f], \"heading\": %.1f, \"speed\": 100, \"round_trips\": 0}%s\n", k + 1, sx, sy, gx, gy, h, k < N - 1 ? "," : ""
    }
    printf "  ],\n  \"obstacles\": [],\n  \"moving_obstacles\": [],\n"
    printf "  \"nspp\": {\"margin\": 2, \"cell\": 4, \"sector_h\": 4.5, \"sector_deg\": 45"
    if (W > 0) printf ", \"window\": %d", W
    printf "},\n  \"method\": \"nspp\"\n}\n"
}'
