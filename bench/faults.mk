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

# The mover maps over fault seeds (docs/faults.md#measured): every maps/movers*.json under
# F1 and F2, fault seeds BM_FIRST..BM_LAST (80 runs; about a minute on 2 cores).
BM_DIR   := $(BUILD)/bench/movers
BM_FIRST ?= 1
BM_LAST  ?= 10
BM_MAPS  := $(sort $(wildcard maps/movers*.json))

.PHONY: bench-movers bench-movers-table
bench:: bench-movers

## the mover maps under F1 and F2 over fault seeds 1-10: runs with a contact, all in, makespan (a minute)
bench-movers: testbed
	$(call bench_doc,bench-movers)
bench-movers-table: testbed
	@echo "\$$ tools/bench_movers.py $(BUILD)/testbed $(BF_JOBS) $(BM_DIR) $(BM_FIRST) $(BM_LAST) --contacts $(BM_MAPS)"
	@python3 tools/bench_movers.py $(BUILD)/testbed $(BF_JOBS) $(BM_DIR) $(BM_FIRST) $(BM_LAST) --contacts $(BM_MAPS)
