# Path priority vs moving priority (docs/paper.md#moving-priority): NSPP with
# nspp.priority_mode "path" and "moving" on the same seeded circle-8 and circle-16
# samples (ROA and ORCA beside them) and on every map once, with the time in state.
# A few minutes on 2 cores.
BPR_DIR       := $(BUILD)/bench/priority
BPR_JOBS      ?= $(JOBS)
BPR_SAMPLES8  ?= 200
BPR_SAMPLES16 ?= 20
BPR_MAPS      := $(filter-out maps/schema.json maps/circle%.json maps/warehouse_%.json,$(sort $(wildcard maps/*.json)))

.PHONY: bench-priority bench-priority-table
bench:: bench-priority

## path vs moving priority: circle-8/16 samples and every map in both modes, with time in state (minutes)
bench-priority: testbed
	$(call bench_doc,bench-priority)
bench-priority-table: testbed
	@echo "\$$ tools/bench_priority.py $(BUILD)/testbed $(BPR_JOBS) $(BPR_DIR) $(BPR_SAMPLES8) $(BPR_SAMPLES16) MAP..."
	@python3 tools/bench_priority.py $(BUILD)/testbed $(BPR_JOBS) $(BPR_DIR) $(BPR_SAMPLES8) $(BPR_SAMPLES16) $(BPR_MAPS)
