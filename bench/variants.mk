# circle-8 in all 5 040 orders (robot 1 at P1), NSPP only, under the two fault sets the
# faults issue names (docs/faults.md, seed 1): F1 and F2. The fault-free, default sweep of
# every method is bench-sweep's. Minutes on 2 cores.
BVAR_DIR  := $(BUILD)/bench/variants
BVAR_JOBS ?= $(JOBS)
BVAR_F1   := seed=1,pose_noise_px=3,heading_noise_rad=0.01,pose_latency_s=0.04,latency_s=0.1,loss=0.1,wheel_gain=0.1,wheel_noise=0.05
BVAR_F2   := seed=1,pose_noise_px=6,heading_noise_rad=0.03,latency_s=0.25,loss=0.3

.PHONY: bench-variants bench-variants-table
bench:: bench-variants

## circle-8 in all 5 040 orders, NSPP under the fault sets F1 and F2 (minutes)
bench-variants: testbed
	$(call bench_doc,bench-variants)
bench-variants-table: testbed
	@echo "\$$ $(BUILD)/testbed maps/circle8.json --sweep --method nspp --jobs $(BVAR_JOBS) --faults $(BVAR_F1) --out $(BVAR_DIR)/f1"
	@/usr/bin/time -f "wall %e s" $(BUILD)/testbed maps/circle8.json --sweep --method nspp --jobs $(BVAR_JOBS) --faults $(BVAR_F1) --out $(BVAR_DIR)/f1
	@echo
	@echo "\$$ $(BUILD)/testbed maps/circle8.json --sweep --method nspp --jobs $(BVAR_JOBS) --faults $(BVAR_F2) --out $(BVAR_DIR)/f2"
	@/usr/bin/time -f "wall %e s" $(BUILD)/testbed maps/circle8.json --sweep --method nspp --jobs $(BVAR_JOBS) --faults $(BVAR_F2) --out $(BVAR_DIR)/f2
