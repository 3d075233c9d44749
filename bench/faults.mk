# The fault matrix (docs/faults.md): NSPP on Box2D without faults, under F1 and F2, with
# stalled robots and on the mover maps: seeded circle sweeps (BF_SAMPLES circle-8 orders,
# an eighth as many circle-16, a twentieth circle-32) and every maps/*.json once.
# A few minutes on 2 cores; the full 5 040-order circle-8 sweeps under F1 and F2 are
# bench-variants' (bench/variants.mk).
BF_DIR     := $(BUILD)/bench/faults
BF_JOBS    ?= $(JOBS)
BF_SAMPLES ?= 40
BF_MAPS    := $(filter-out maps/schema.json maps/circle%.json maps/warehouse_%.json,$(sort $(wildcard maps/*.json)))

.PHONY: bench-faults bench-faults-table
bench:: bench-faults

## the fault matrix: no faults, F1, F2, stalls, movers on circle samples and every map (minutes)
bench-faults: testbed
	$(call bench_doc,bench-faults)
bench-faults-table: testbed
	@echo "\$$ tools/bench_faults.py $(BUILD)/testbed $(BF_JOBS) $(BF_DIR) $(BF_SAMPLES) MAP..."
	@python3 tools/bench_faults.py $(BUILD)/testbed $(BF_JOBS) $(BF_DIR) $(BF_SAMPLES) $(BF_MAPS)
