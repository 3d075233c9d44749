# Voronoi benchmark: scaling 100 ... 100 000 sites, RAM at NSPP_MAX_SITES 384
# and 512, and callgrind's instruction count of one n = 1000 build.
# Objects live in $(BUILD)/bench/voronoi/ (own NSPP_MAX_SITES, never mixed with host/).
BV_DIR   := $(BUILD)/bench/voronoi
BV_FLAGS := -Iinclude -std=c11 -O2 -g -DNSPP_MAX_SITES=131072 -DNSPP_NO_ASSERT
BV_REF_JC := 4500000
BV_REF_BOOST := 8100000

.PHONY: bench-voronoi bench-voronoi-table
bench:: bench-voronoi

$(BV_DIR)/%.o: src/%.c $(wildcard include/nspp/*.h src/*.h src/voronoi/*)
	@mkdir -p $(@D)
	$(CC) $(BV_FLAGS) -c $< -o $@
BV_SRC   := $(sort $(wildcard src/voronoi*.c)) src/types.c
$(BV_DIR)/bench_voronoi: bench/bench_voronoi.c $(BV_SRC:src/%.c=$(BV_DIR)/%.o)
	$(CC) $(BV_FLAGS) $^ -o $@ -lm
$(BV_DIR)/size_%: include/nspp/voronoi.h
	@mkdir -p $(@D)
	@printf '#include <stdio.h>\n#include <nspp/voronoi.h>\nint main(void){printf("%%zu\\n", sizeof(nspp_voronoi));return 0;}\n' > $@.c
	@$(CC) -Iinclude -std=c11 -DNSPP_MAX_SITES=$* $@.c -o $@

## Voronoi scaling from 100 to 100 000 sites, its RAM, instructions of one n = 1 000 build
bench-voronoi: $(BV_DIR)/bench_voronoi $(BV_DIR)/size_384 $(BV_DIR)/size_512 | deps-bench
	$(call bench_doc,bench-voronoi)
bench-voronoi-table: $(BV_DIR)/bench_voronoi $(BV_DIR)/size_384 $(BV_DIR)/size_512 | deps-bench
	@echo "\$$ $(BV_DIR)/bench_voronoi"
	@$(BV_DIR)/bench_voronoi
	@echo "sizeof(nspp_voronoi): NSPP_MAX_SITES=384 -> $$($(BV_DIR)/size_384) bytes, 512 -> $$($(BV_DIR)/size_512) bytes"
	@for s in 1 1000; do \
	  echo "\$$ valgrind --tool=callgrind --toggle-collect=nspp_voronoi_build $(BV_DIR)/bench_voronoi --once 1000 $$s"; \
	  ir=$$(valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect=nspp_voronoi_build \
	        $(BV_DIR)/bench_voronoi --once 1000 $$s 2>&1 | sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'); \
	  awk -v ir=$$ir -v jc=$(BV_REF_JC) -v bo=$(BV_REF_BOOST) -v s=$$s 'BEGIN{printf "  n=1000 scale %s: %d instructions (%.0f per site); vs jc_voronoi 4.5M: %.2fx, vs Boost.Polygon 8.1M: %.2fx, target 2.2M: %s\n", s, ir, ir/1000, ir/jc, ir/bo, ir <= 2200000 ? "met" : "missed"}'; \
	done

# Output hashes (bench_voronoi --hash: 7 000 diagrams) in builds that flip each Voronoi
# build switch (include/nspp/voronoi.h): none may change the output, so every build
# gives the default's hash for spans up to 880 px, and every build with
# NSPP_VORONOI_INT128 its hash for the wide spans too (the others reject them).
BV_HASH_VARIANTS := default: narrow:-DNSPP_VORONOI_WIDE=0 \
  int128_0:-DNSPP_VORONOI_INT128=0 narrow_key64:-DNSPP_VORONOI_WIDE=0@-DNSPP_VORONOI_KEY64=1 \
  row_parts_0:-DNSPP_VORONOI_ROW_PARTS=0 narrow_row_parts:-DNSPP_VORONOI_WIDE=0@-DNSPP_VORONOI_ROW_PARTS=1 \
  arc_pos_0:-DNSPP_VORONOI_ARC_POS=0 tie_cache_0:-DNSPP_VORONOI_TIE_CACHE=0 \
  event_vertex_0:-DNSPP_VORONOI_EVENT_VERTEX=0 inline_hot_0:-DNSPP_VORONOI_INLINE_HOT=0 \
  native_int128_0:-DNSPP_VORONOI_NATIVE_INT128=0 native_int64_0:-DNSPP_VORONOI_NATIVE_INT64=0 \
  double_key_0:-DNSPP_VORONOI_DOUBLE_KEY=0
.PHONY: bench-voronoi-hash
bench-voronoi-hash:
	@mkdir -p $(BV_DIR)
	@echo "bench-voronoi-hash: output hashes of bench_voronoi --hash per build switch (spans <= 880 px | <= 880 000 px)"
	@ref=""; refw=""; bad=0; \
	for v in $(BV_HASH_VARIANTS); do \
	  name=$${v%%:*}; fl=$$(echo "$${v#*:}" | tr @ ' '); \
	  $(CC) $(BV_FLAGS) $$fl $(BV_SRC) bench/bench_voronoi.c -o $(BV_DIR)/hash_$$name -lm || exit 1; \
	  out=$$($(BV_DIR)/hash_$$name --hash); h=$$(echo "$$out" | sed -n '1s/.*hash //p'); hw=$$(echo "$$out" | sed -n '2s/.*hash //p'); \
	  int128=$$(printf '#include <nspp/voronoi.h>\nNSPP_VORONOI_INT128\n' | $(CC) -Iinclude $$fl -E -P - | tail -1); \
	  [ -z "$$ref" ] && ref=$$h && refw=$$hw; \
	  ok=ok; [ "$$h" = "$$ref" ] || ok=DIFFERS; [ "$$int128" != 1 ] || [ "$$hw" = "$$refw" ] || ok=DIFFERS; \
	  [ $$ok = ok ] || bad=1; \
	  printf '  %-18s %s | %s  %s  (%s)\n' $$name $$h $$hw $$ok "$${fl:-defaults}"; \
	done; \
	if [ $$bad = 0 ]; then echo "  same output in every build"; else echo "bench-voronoi-hash: a build switch changed the output"; exit 1; fi
