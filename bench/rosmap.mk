# ROS map floors (docs/ros-maps.md): synthetic warehouse floors of 5 ... 150 m at 0.03 /
# 0.05 / 0.1 m cells, imported and run once on Box2D, with import and plan times; from
# 30 m on with the warehouse build (testbed-warehouse). Not part of `make bench` (more
# than an hour of Box2D runs on two cores); python3 writes the floors. Writes its section of
# docs/benchmarks.md.
.PHONY: bench-ros bench-ros-table
## ROS-map floors of 5 to 150 m imported and run once on Box2D with import and plan times (not part of make bench: more than an hour; python3 writes the floors)
bench-ros: testbed testbed-warehouse
	$(call bench_doc,bench-ros)
bench-ros-table: testbed testbed-warehouse
	@echo "\$$ bench/ros_floors.sh $(BUILD)"
	@bench/ros_floors.sh $(BUILD)
