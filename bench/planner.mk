# Planner benchmark: one replan per paper-like map with 1, 3 and 8
# higher-priority robots in view; median microseconds per phase and callgrind
# instruction counts per phase (inclusive cost of each phase's entry point inside
# nspp_planner_plan). Built at the firmware capacities (NSPP_MAX_SITES 256,
# NSPP_GRID_MAX_CELLS 48416 = 880 x 880 at 4 px) so the workspace figure is the one a
# 64 KiB Cortex-M4F would hold. Objects live in $(BUILD)/bench/planner/.
BP_DIR   := $(BUILD)/bench/planner
BP_FLAGS := -Iinclude -I$(GEN) -std=c11 -O2 -g -DNSPP_NO_ASSERT -DNSPP_MAX_SITES=256 -DNSPP_GRID_MAX_CELLS=48416 -D_POSIX_C_SOURCE=200809L
BP_SRC   := $(patsubst src/%.c,%,$(wildcard src/*.c))
BP_OBJ   := $(BP_SRC:%=$(BP_DIR)/%.o)
BP_MAPS  := fig12a fig12b fig12c fig12d fig9

.PHONY: bench-planner bench-planner-table
bench:: bench-planner

$(BP_DIR)/%.o: src/%.c $(wildcard include/nspp/*.h src/*.h)
	@mkdir -p $(@D)
	$(CC) $(BP_FLAGS) -c $< -o $@
$(BP_DIR)/bench_planner: bench/bench_planner.c $(PM_HEADERS) $(BP_OBJ)
	$(CC) $(BP_FLAGS) bench/bench_planner.c $(BP_OBJ) -o $@ -lm

# Phase entry points, in pipeline order (sites, Voronoi, pruning, attach, Dijkstra, shortcut).
BP_FUNCS := nspp_gvd_sites_disks nspp_voronoi_build nspp_gvd_build nspp_gvd_attach \
            nspp_graph_shortest_path_any_angle nspp_shortcut_path nspp_shortcut_tighten

## one replan per paper map with 1, 3 and 8 robots in view: time and instructions per phase
bench-planner: $(BP_DIR)/bench_planner
	$(call bench_doc,bench-planner)
bench-planner-table: $(BP_DIR)/bench_planner
	@echo "\$$ $(BP_DIR)/bench_planner"
	@$(BP_DIR)/bench_planner
	@echo "instructions per replan (valgrind --tool=callgrind --toggle-collect=nspp_planner_plan $(BP_DIR)/bench_planner --once MAP K):"
	@printf '  %-7s %2s %9s | %8s %8s %8s %8s %8s %8s %8s\n' map k total sites voronoi prune attach dijkstra shortcut tighten
	@for m in $(BP_MAPS); do for k in 1 3 8; do \
	  out=$(BP_DIR)/cg.$$m.$$k; \
	  valgrind --tool=callgrind --callgrind-out-file=$$out --toggle-collect=nspp_planner_plan \
	    $(BP_DIR)/bench_planner --once $$m $$k >/dev/null 2>&1; \
	  callgrind_annotate --inclusive=yes $$out 2>/dev/null > $$out.txt; \
	  tot=$$(sed -n 's/^ *\([0-9,]*\) .*PROGRAM TOTALS.*/\1/p' $$out.txt | tr -d ,); \
	  line="$$(printf '  %-7s %2s %9s |' $$m $$k $$tot)"; \
	  for f in $(BP_FUNCS); do \
	    v=$$(grep -E "[ :]$$f( |$$)" $$out.txt | head -1 | awk '{print $$1}' | tr -d ,); \
	    line="$$line $$(printf '%8s' $${v:-0})"; \
	  done; echo "$$line"; \
	done; done
	@echo "  (Cortex-M4F target: <= 1 000 000 instructions for fig12b with 8 robots; x86-64 counts are a proxy)"
