# Baselines on mapped floors (docs/baselines.md): every method (nspp, sda, roa, orca,
# whca) once on Box2D on every maps/*.json and on generated shelf floors of 8, 16 and
# 32 robots (tools/gen_shelf.c), BB_JOBS runs at a time; one table per map with
# arrivals, contacts, ATL, MTL, makespan. Runs and floors in $(BUILD)/bench/baselines/.
BB_DIR     := $(BUILD)/bench/baselines
BB_JOBS    ?= $(JOBS)
# The warehouse floors past 880 px need build/testbed-warehouse (docs/scale.md).
BB_MAPS    := $(filter-out maps/schema.json maps/circle128.json maps/warehouse_2000_% maps/warehouse_4000_% maps/warehouse_8000_%,$(sort $(wildcard maps/*.json)))
BB_SHELVES := $(foreach n,8 16 32,$(BB_DIR)/shelf$(n).json)

.PHONY: bench-baselines bench-baselines-table
bench:: bench-baselines

$(BB_DIR)/gen_shelf: tools/gen_shelf.c
	@mkdir -p $(@D)
	$(CC) -std=c11 -Wall -Wextra -Werror -O2 $< -o $@
$(BB_DIR)/shelf%.json: $(BB_DIR)/gen_shelf
	$(BB_DIR)/gen_shelf $* > $@.tmp && mv $@.tmp $@

## every method once on every map and on shelf floors of 8, 16 and 32 robots: a table per map (minutes)
bench-baselines: testbed $(BB_SHELVES)
	$(call bench_doc,bench-baselines)
bench-baselines-table: testbed $(BB_SHELVES)
	@echo "\$$ tools/bench_baselines.sh $(BUILD)/testbed $(BB_JOBS) $(BB_DIR)/runs MAP..."
	@/usr/bin/time -f "wall %e s" tools/bench_baselines.sh $(BUILD)/testbed $(BB_JOBS) $(BB_DIR)/runs $(BB_MAPS) $(BB_SHELVES)
