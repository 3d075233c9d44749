# `make bench`, firmware part: instructions executed on the emulated Cortex-M4F by one
# replan of the fig12b map with 8 robots (robot 8's view: 7 higher-priority robots as
# disks), per planner phase and per measured entry point. QEMU runs the image with
# `-icount shift=0`: one instruction = 1 ns of virtual time, so SysTick (25 MHz processor
# clock) ticks once per 40 instructions, deterministically (see fw_io.h). Resolution 40.
# Target: <= 1 000 000 instructions per replan (under 6 ms at 168 MHz), and the same for
# one full tick of robot 8's agent (decode the 7 higher robots' messages, chain rule,
# view, replan with the previous path, wheel law, sector, encode its own message), the
# worst of 6 ticks.

FW_REPLAN_BUDGET ?= 1000000
FW_TICK_BUDGET ?= 1000000
FW_MHZ ?= 168
# One bench image under -icount (append ,arg=profile for the sampled profile).
FW_ICOUNT_RUN = timeout 60 $(FW_QEMU) $(FW_QEMU_ARGS),arg=fw,arg=icount

# The replan and the agent tick of one bench image: $(1) the image in build/fwimg, $(2) its
# name in the failure line, $(3) what the two lines say it is.
comma := ,
FW_COUNTS = out=$$($(FW_ICOUNT_RUN) -icount shift=0 -kernel $(BUILD)/fwimg/$(1) 2>&1); rc=$$?; \
	  if [ $$rc -ne 0 ]; then echo "$$out" | tail -5; echo "bench-fw: $(2) failed (status $$rc)"; exit 1; fi; \
	  echo "$$out" | awk -v budget=$(FW_REPLAN_BUDGET) -v tb=$(FW_TICK_BUDGET) -v mhz=$(FW_MHZ) -v what="$(3)" ' \
	    $$1=="fw-instr" && $$2=="nspp_planner_plan" { r=$$3 } \
	    $$1=="fw-instr" && $$2=="agent.tick" { a=$$3 } \
	    END { if (r == "") exit 0; \
	      printf "  the replan %s: %d instructions (%.2f ms at %d MHz), budget %d: %s\n", \
	        what, r, r / (mhz * 1000.0), mhz, budget, (r <= budget) ? "PASS" : "OVER"; \
	      if (a != "") printf "  the agent tick %s: %d instructions (%.2f ms at %d MHz), budget %d: %s\n", \
	        what, a, a / (mhz * 1000.0), mhz, tb, (a <= tb) ? "PASS" : "OVER"; }'

.PHONY: bench-fw bench-fw-table bench-firmware bench-firmware-table
# The firmware's budget table (make firmware) goes into the docs with the bench figures.
bench:: bench-firmware bench-fw
## make firmware's report (sizes, budget, workspaces, worst-case stack) into docs/benchmarks.md
bench-firmware: firmware
	$(call bench_doc,bench-firmware)
bench-firmware-table: firmware
## instructions per replan and per phase on the emulated Cortex-M4F (QEMU -icount), a sampled profile
bench-fw: $(BUILD)/fwimg/nspp_fw_bench.elf $(BUILD)/fwimg/nspp_fw_bench_lto.elf $(BUILD)/fwimg/nspp_fw_bench_real.elf $(BUILD)/fwimg/nspp_fw_bench_real_lto.elf
	$(call bench_doc,bench-fw)
bench-fw-table: $(BUILD)/fwimg/nspp_fw_bench.elf $(BUILD)/fwimg/nspp_fw_bench_lto.elf $(BUILD)/fwimg/nspp_fw_bench_real.elf $(BUILD)/fwimg/nspp_fw_bench_real_lto.elf   # bench images (main.c); FW_B is set later, in fw.mk
	@echo "bench-fw: instructions on the emulated Cortex-M4F (qemu -icount shift=0, SysTick, resolution 40)"
	@out=$$($(FW_ICOUNT_RUN) -icount shift=0 -kernel $< 2>&1); rc=$$?; \
	  if [ $$rc -ne 0 ]; then echo "$$out" | tail -5; echo "bench-fw: the image failed (status $$rc)"; exit 1; fi; \
	  echo "$$out" | grep -v '^fw-' | sed 's/^/  /'; \
	  echo "$$out" | awk -v budget=$(FW_REPLAN_BUDGET) -v tb=$(FW_TICK_BUDGET) -v mhz=$(FW_MHZ) ' \
	    $$1=="fw-instr" { n[++k]=$$2; v[$$2]=$$3 } \
	    $$1=="fw-stack" { s[$$2]=$$3 } \
	    END { if (k == 0) { print "  no instruction counts (is -icount on?)"; exit 1 } \
	      printf "  %-28s %12s %9s %8s\n", "measured call / phase", "instructions", "ms@" mhz "MHz", "stack B"; \
	      for (i = 1; i <= k; i++) printf "  %-28s %12d %9.2f %8s\n", n[i], v[n[i]], v[n[i]] / (mhz * 1000.0), (n[i] in s) ? s[n[i]] : ""; \
	      r = v["nspp_planner_plan"]; \
	      if (r == "") { print "  replan: the image printed no count for nspp_planner_plan"; exit 1 } \
	      printf "  replan of robot 8 (7 disks): %d instructions, budget %d: %s\n", r, budget, (r <= budget) ? "PASS" : "OVER"; \
	      a = v["agent.tick"]; \
	      if (a != "") printf "  one agent tick of robot 8 (decode 7 messages + chain rule + view + replan + law + sector + encode), worst of 6: %d instructions, budget %d: %s\n", a, tb, (a <= tb) ? "PASS" : "OVER"; }'
	@$(call FW_COUNTS,nspp_fw_bench_lto.elf,the LTO image,linked with LTO$(comma) as the shipped image)
	@echo "bench-fw: the real-floor image (nspp_fw_real_config.h: every real-floor switch on; docs/firmware.md#real-floor-image)"
	@$(call FW_COUNTS,nspp_fw_bench_real.elf,the real-floor image,of the real-floor image)
	@$(call FW_COUNTS,nspp_fw_bench_real_lto.elf,the real-floor LTO image,of the real-floor image linked with LTO$(comma) as it ships)
	@echo "bench-fw: the warehouse-floor image (nspp_fw_floor_config.h: a $(FW_FLOOR_SIZE) px floor in flash$(comma) a 300 px window; docs/firmware.md#a-real-floor)"
	@$(call FW_COUNTS,nspp_fw_floor$(FW_FLOOR_SIZE).elf,the warehouse-floor image,of the warehouse-floor image (robot 1's leg across the floor$(comma) spliced$(comma) no robot in view; the last of 4 ticks))
	@echo "bench-fw: where the replan goes (sampled every 4000 instructions under -icount; top functions)"
	@$(FW_ICOUNT_RUN),arg=profile -icount shift=0 -kernel $< 2>&1 | \
	  awk '$$1=="fw-prof" && $$2 != "lost" {print $$2, $$3}' > $(BUILD)/fwimg/profile.txt; \
	  if [ ! -s $(BUILD)/fwimg/profile.txt ]; then echo "  no samples"; exit 0; fi; \
	  cut -d' ' -f1 $(BUILD)/fwimg/profile.txt | $(CROSS)addr2line -f -e $< | awk 'NR%2==1' > $(BUILD)/fwimg/profile.fn; \
	  paste -d' ' $(BUILD)/fwimg/profile.fn $(BUILD)/fwimg/profile.txt | \
	  awk '{n[$$1]+=$$3; t+=$$3} END {for (f in n) printf "%d %s\n", n[f], f; print t, "TOTAL"}' | sort -rn | \
	  awk 'NR==1{t=$$1; next} NR<=16 {printf "  %5.1f%%  %s\n", 100*$$1/t, $$2}'
