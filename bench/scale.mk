# Warehouse scaling (docs/scale.md): per-plan CPU time against floor area at a fixed
# shelf density (880 ... 8000 px floors of racks 200 x 60 px and 120 px aisles) with the
# log-log slope, and per-tick fleet time against the number of robots. Built at the
# warehouse capacities (WAREHOUSE_CAPS in the Makefile: the config.h defaults hold the
# paper's 880 px maps only). Objects live in $(BUILD)/bench/scale/.
BS_DIR   := $(BUILD)/bench/scale
BS_FLAGS := -Iinclude -Itools -I$(GEN) -std=c11 -O2 -g -DNSPP_NO_ASSERT -D_POSIX_C_SOURCE=200809L $(WAREHOUSE_CAPS) $(WH_ROBOTS)
BS_SRC   := $(patsubst src/%.c,%,$(wildcard src/*.c))
BS_OBJ   := $(BS_SRC:%=$(BS_DIR)/%.o)

.PHONY: bench-scale bench-scale-table
bench:: bench-scale

$(BS_DIR)/%.o: src/%.c $(wildcard include/nspp/*.h src/*.h) $(WH_CAPS_FILE)
	@mkdir -p $(@D)
	$(CC) $(BS_FLAGS) -c $< -o $@
$(BS_DIR)/bench_scale: bench/bench_scale.c tools/warehouse.h $(PM_HEADERS) $(BS_OBJ)
	$(CC) $(BS_FLAGS) bench/bench_scale.c $(BS_OBJ) -o $@ -lm

## warehouse floors 880 ... 8000 px: per-plan CPU time against area (log-log slope), per-tick time against robots
bench-scale: $(BS_DIR)/bench_scale
	$(call bench_doc,bench-scale)
bench-scale-table: $(BS_DIR)/bench_scale
	@echo "\$$ $(BS_DIR)/bench_scale"
	@$(BS_DIR)/bench_scale
