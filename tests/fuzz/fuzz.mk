# libFuzzer targets (clang), included by the Makefile. `make fuzz` builds every
# tests/fuzz/fuzz_*.c into $(BUILD)/fuzz/ and runs each for FUZZ_SECONDS (geom,
# merge, msg, planner, roadmap, scenario, sweep, voronoi); a crash fails the run and its input is
# kept in $(BUILD)/fuzz/crashes/. Seeds: tests/fuzz/corpus/<target>/ (read only; the
# growing corpus is $(BUILD)/fuzz/corpus/<target>/), and for the scenario loader also
# maps/ and tests/data/. Not part of `make test`.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 30
FUZZ_CXX     ?= clang++
FUZZ_SAN     := -g -O1 -fno-omit-frame-pointer -fsanitize=address,undefined,float-cast-overflow,float-divide-by-zero \
                -fno-sanitize-recover=all
# Library sources keep the src/ warning flags. clang (14) also reports unused static
# functions that gcc ignores; they stay visible as warnings here but do not stop fuzzing.
FUZZ_NOERR   := -Wno-error=unused-function
FUZZ_SRC     := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_TARGETS := $(FUZZ_SRC:tests/fuzz/fuzz_%.c=%)
FUZZ_BINS    := $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz_%)
FUZZ_LIBOBJ  := $(LIB_SRC:%.c=$(BUILD)/fuzz/%.o)
# The scenario loader (with its ROS map hook and reachability check) and the method names it parses (no Box2D, no rendering).
FUZZ_TBOBJ   := $(BUILD)/fuzz/testbed/scenario.o $(BUILD)/fuzz/testbed/reach.o $(BUILD)/fuzz/testbed/rosmap.o $(BUILD)/fuzz/testbed/baselines.o $(BUILD)/fuzz/testbed/faults.o $(BUILD)/fuzz/testbed/baselines_route.o $(BUILD)/fuzz/testbed/baselines_whca.o
# The sweep and merge targets link the whole testbed (sweep.c calls the run loop,
# sweep_out.c the plots and, through them, Box2D and OSMesa), though they only call its
# pure parts.
FUZZ_TBALL   := $(TB_LIBSRC:%.c=$(BUILD)/fuzz/%.o) $(TB_CXX:%.cpp=$(BUILD)/fuzz/%.o)
FUZZ_WHOLE   := sweep merge

$(BUILD)/fuzz/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(CPPFLAGS) $(WARN) $(FUZZ_NOERR) $(FUZZ_SAN) -fsanitize=fuzzer-no-link -c $< -o $@
$(BUILD)/fuzz/testbed/%.o: testbed/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(TB_CFLAGS) $(FUZZ_NOERR) $(FUZZ_SAN) -fsanitize=fuzzer-no-link -c $< -o $@
$(BUILD)/fuzz/testbed/%.o: testbed/%.cpp
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(TB_CXXFLAGS) $(FUZZ_SAN) -fsanitize=fuzzer-no-link -c $< -o $@
FUZZ_TCFLAGS := $(CPPFLAGS) -Itestbed $(CJSON_CFLAGS) -std=c11 -Wall -Wextra -Werror -D_POSIX_C_SOURCE=200809L
$(FUZZ_WHOLE:%=$(BUILD)/fuzz/fuzz_%): $(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_LIBOBJ) $(FUZZ_TBALL)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_TCFLAGS) $(FUZZ_SAN) -fsanitize=fuzzer-no-link -c $< -o $@.o
	$(FUZZ_CXX) $(FUZZ_SAN) -fsanitize=fuzzer -o $@ $@.o $(FUZZ_TBALL) $(FUZZ_LIBOBJ) $(TB_LIBS)
$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_LIBOBJ) $(FUZZ_TBOBJ)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_TCFLAGS) $(FUZZ_SAN) -fsanitize=fuzzer $< -o $@ $(FUZZ_LIBOBJ) $(FUZZ_TBOBJ) -lcjson -lpng -lm

.SECONDARY: $(FUZZ_LIBOBJ) $(FUZZ_TBOBJ) $(FUZZ_TBALL)
.PHONY: fuzz-build fuzz-run
## build the libFuzzer targets into $(BUILD)/fuzz/ without running them
fuzz-build: $(FUZZ_BINS)
## run each libFuzzer target for FUZZ_SECONDS (no set-up)
fuzz-run: fuzz-build
	@tests/fuzz/run_fuzz.sh "$(BUILD)" "$(FUZZ_SECONDS)" $(FUZZ_TARGETS)
fuzz:: deps-fuzz
	@$(MAKE) --no-print-directory fuzz-run
