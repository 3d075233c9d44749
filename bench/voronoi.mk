# Voronoi benchmark (issue 3): scaling 100 ... 100 000 sites, RAM at NSPP_MAX_SITES 384
# and 512, and callgrind's instruction count of one n = 1000 build.
# Objects live in $(BUILD)/bench/voronoi/ (own NSPP_MAX_SITES, never mixed with host/).
BV_DIR   := $(BUILD)/bench/voronoi
BV_FLAGS := -Iinclude -std=c11 -O2 -g -DNSPP_MAX_SITES=131072 -DNSPP_NO_ASSERT
BV_REF_JC := 4500000
BV_REF_BOOST := 8100000

.PHONY: bench-voronoi
bench:: bench-voronoi

$(BV_DIR)/%.o: src/%.c $(wildcard include/nspp/*.h src/*.h)
	@mkdir -p $(@D)
	$(CC) $(BV_FLAGS) -c $< -o $@
BV_SRC   := $(sort $(wildcard src/voronoi*.c)) src/types.c
$(BV_DIR)/bench_voronoi: bench/bench_voronoi.c $(BV_SRC:src/%.c=$(BV_DIR)/%.o)
	$(CC) $(BV_FLAGS) $^ -o $@ -lm
$(BV_DIR)/size_%: include/nspp/voronoi.h
	@mkdir -p $(@D)
	@printf '#include <stdio.h>\n#include <nspp/voronoi.h>\nint main(void){printf("%%zu\\n", sizeof(nspp_voronoi));return 0;}\n' > $@.c
	@$(CC) -Iinclude -std=c11 -DNSPP_MAX_SITES=$* $@.c -o $@

bench-voronoi: $(BV_DIR)/bench_voronoi $(BV_DIR)/size_384 $(BV_DIR)/size_512 | deps-bench
	@echo "\$$ $(BV_DIR)/bench_voronoi"
	@$(BV_DIR)/bench_voronoi
	@echo "sizeof(nspp_voronoi): NSPP_MAX_SITES=384 -> $$($(BV_DIR)/size_384) bytes, 512 -> $$($(BV_DIR)/size_512) bytes"
	@for s in 1 1000; do \
	  echo "\$$ valgrind --tool=callgrind --toggle-collect=nspp_voronoi_build $(BV_DIR)/bench_voronoi --once 1000 $$s"; \
	  ir=$$(valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect=nspp_voronoi_build \
	        $(BV_DIR)/bench_voronoi --once 1000 $$s 2>&1 | sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'); \
	  awk -v ir=$$ir -v jc=$(BV_REF_JC) -v bo=$(BV_REF_BOOST) -v s=$$s 'BEGIN{printf "  n=1000 scale %s: %d instructions (%.0f per site); vs jc_voronoi 4.5M: %.2fx, vs Boost.Polygon 8.1M: %.2fx, target 2.2M: %s\n", s, ir, ir/1000, ir/jc, ir/bo, ir <= 2200000 ? "met" : "missed"}'; \
	done
