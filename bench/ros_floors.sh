#!/usr/bin/env bash
# Synthetic warehouse floors (bench/ros_floor.py) imported and run once on Box2D: for
# each side (m) and cell size (m), the import line of `testbed --import-ros ... --robots
# 8` with its wall time and, when it imports, the run's result, contacts and plan times.
# Floors up to 20 m run on the default build (config.h capacities); from 30 m on on the
# warehouse build (WAREHOUSE_CAPS, `make testbed-warehouse`, docs/scale.md): from 40 m the
# default capacities do not hold the floor, and at 30 m they force a 12 px grid cell
# (docs/ros-maps.md#limits-measured-today).
# usage: bench/ros_floors.sh [BUILD_DIR] ("make bench-ros"); ROS_SIDES, ROS_CELLS and
# ROS_BIG_CELLS (cells for sides of 100 m and more) choose the floors.
set -u
build=${1:-build}
dir=$build/bench/ros
mkdir -p "$dir"
sides=${ROS_SIDES:-5 10 20 30 40 50 100 150}
cells=${ROS_CELLS:-0.03 0.05 0.1}
big_cells=${ROS_BIG_CELLS:-0.05}
echo "sides (m): $sides; cells (m): $cells (from 100 m: $big_cells); 8 robots, radius 0.2 m, 1 m/s"
now() { date +%s.%N; }
for side in $sides; do
  tb=$build/testbed
  if [ "${side%.*}" -ge 30 ]; then tb=$build/testbed-warehouse; fi
  cs=$cells
  if [ "${side%.*}" -ge 100 ]; then cs=$big_cells; fi
  for cell in $cs; do
    stem=$dir/floor_${side}m_${cell}
    rm -f "$stem.json"
    python3 bench/ros_floor.py "$side" "$cell" "$stem"
    t0=$(now)
    line=$("$tb" --import-ros "$stem.yaml" -o "$stem.json" --robots 8 2>&1 | head -n 1)
    t1=$(now)
    echo "${side} m, ${cell} m cells, ${tb##*/}: ${line#$dir/}"
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "    import: %.1f s wall\n", b - a }'
    if [ -f "$stem.json" ]; then
      out=$("$tb" "$stem.json")
      echo "$out" | grep -E '^(result|collisions)' | sed 's/^/    /'
      echo "$out" | grep -E '^planner' | sed -E 's/^planner: /    plans: /'
      echo "$out" | grep -E '^run' | sed -E 's/^run: /    run: /'
    fi
  done
done
