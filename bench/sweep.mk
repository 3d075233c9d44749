# Circle-benchmark sweeps (paper §4.2): every configuration of four and eight
# robots (robot 1 at P1: 6 and 5040) for nspp, sda, roa and orca, plus seeded samples of
# 16 and 32 robots. Each sweep prints its summary table with the command that made it;
# results, plots and best/worst pictures go to $(BUILD)/sweep/<map>/.
# SWEEP_JOBS (default: every core), SWEEP_SAMPLES16 / SWEEP_SAMPLES32 (seeded samples).
# Measured on 2 shared cores (commit after 7639dc0): circle4 2.3 s, circle8 (20 160 runs)
# 467 s; circle16 about 1 min and circle32 about 1.5 min extrapolated from 8 and 2
# samples: about 11 minutes in all.
SWEEP_JOBS      ?= $(JOBS)
SWEEP_SAMPLES16 ?= 100
SWEEP_SAMPLES32 ?= 20
SWEEP_CMD = $(BUILD)/testbed maps/$(1).json --sweep --method all --jobs $(SWEEP_JOBS) --out $(BUILD)/sweep/$(1) $(2)

.PHONY: bench-sweep bench-sweep-quick
bench:: bench-sweep

define sweep_one
	@echo "\$$ $(call SWEEP_CMD,$(1),$(2))"
	@/usr/bin/time -f "wall %e s" $(call SWEEP_CMD,$(1),$(2))
	@echo
endef

bench-sweep: testbed
	@if [ ! -x $(BUILD)/testbed ]; then echo "bench-sweep: the testbed is not built yet (testbed/main.c missing)"; exit 1; fi
	$(call sweep_one,circle4,)
	$(call sweep_one,circle8,)
	$(call sweep_one,circle16,--samples $(SWEEP_SAMPLES16) --seed 2021)
	$(call sweep_one,circle32,--samples $(SWEEP_SAMPLES32) --seed 2021)

# A few minutes: four robots in full, 200 seeded eight-robot configurations.
bench-sweep-quick: testbed
	$(call sweep_one,circle4,)
	$(call sweep_one,circle8,--samples 200 --seed 2021)
