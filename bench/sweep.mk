# Circle-benchmark sweeps (paper §4.2): every configuration of four and eight
# robots (robot 1 at P1: 6 and 5040) for nspp, sda, roa, orca and whca, plus seeded samples of
# 16 and 32 robots. Each sweep prints its summary table with the command that made it;
# results, plots and best/worst pictures go to $(BUILD)/sweep/<map>/.
# SWEEP_JOBS (default: every core), SWEEP_SAMPLES16 / SWEEP_SAMPLES32 (seeded samples).
# Each sweep's wall time is printed under its table (docs/benchmarks.md#bench-sweep);
# the 20 160 eight-robot runs take most of it.
SWEEP_JOBS      ?= $(JOBS)
SWEEP_SAMPLES16 ?= 100
SWEEP_SAMPLES32 ?= 20
SWEEP_CMD = $(BUILD)/testbed maps/$(1).json --sweep --method all --jobs $(SWEEP_JOBS) --out $(BUILD)/sweep/$(1) $(2)

.PHONY: bench-sweep bench-sweep-table bench-sweep-quick bench-sweep-quick-table
bench:: bench-sweep

define sweep_one
	@echo "\$$ $(call SWEEP_CMD,$(1),$(2))"
	@/usr/bin/time -f "wall %e s" $(call SWEEP_CMD,$(1),$(2))
	@echo
endef

## the circle sweeps on Box2D: circle4 and circle8 in full, circle16 and circle32 sampled (minutes)
bench-sweep: testbed
	$(call bench_doc,bench-sweep)
bench-sweep-table: testbed
	$(call sweep_one,circle4,)
	$(call sweep_one,circle8,)
	$(call sweep_one,circle16,--samples $(SWEEP_SAMPLES16) --seed 2021)
	$(call sweep_one,circle32,--samples $(SWEEP_SAMPLES32) --seed 2021)

# A few minutes: four robots in full, 200 seeded eight-robot configurations.
## bench-sweep's short form: circle4 in full and 200 seeded circle8 configurations
bench-sweep-quick: testbed
	$(call bench_doc,bench-sweep-quick)
bench-sweep-quick-table: testbed
	$(call sweep_one,circle4,)
	$(call sweep_one,circle8,--samples 200 --seed 2021)
