#!/usr/bin/env bash
# Which synthetic warehouse floors (bench/ros_floor.py) fit the library's capacities
# today: for each side (m) and cell size (m), the import line of
# `testbed --import-ros ... --robots 8` and, when it imports, the result of one Box2D
# run. usage: bench/ros_floors.sh [BUILD_DIR] ("make bench-ros")
set -u
build=${1:-build}
tb=$build/testbed
dir=$build/bench/ros
mkdir -p "$dir"
for side in ${ROS_SIDES:-5 10 20 30 40 50 100}; do
  for cell in ${ROS_CELLS:-0.03 0.05 0.1}; do
    stem=$dir/floor_${side}m_${cell}
    rm -f "$stem.json"
    python3 bench/ros_floor.py "$side" "$cell" "$stem"
    line=$("$tb" --import-ros "$stem.yaml" -o "$stem.json" --robots 8 2>&1 | head -n 1)
    run=""
    if [ -f "$stem.json" ]; then
      run=$("$tb" "$stem.json" | grep -E '^(result|collisions)' | tr '\n' ' ')
    fi
    echo "${side} m, ${cell} m cells: ${line#$dir/}"
    if [ -n "$run" ]; then echo "    run: $run"; fi
  done
done
