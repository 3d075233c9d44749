# ROS map floors: which synthetic warehouse sizes (5 ... 100 m, 0.03 / 0.05 / 0.1 m cells)
# import and run clean at today's capacities (docs/ros-maps.md). Not part of `make bench`
# (about ten minutes of Box2D runs); python3 writes the floors.
.PHONY: bench-ros
## ROS-map floors of 5 to 100 m imported and run once on Box2D (not part of make bench: about ten minutes; python3 writes the floors)
bench-ros: testbed
	@bench/ros_floors.sh $(BUILD)
