# NSPP — library, testbed, tests, firmware checks and benchmarks.
# `make help` lists every target: the `## ` line above a target's rule describes it.
# Everything is built under $(BUILD)/.

.DEFAULT_GOAL := all
SHELL := /bin/bash

CC      ?= gcc
CXX     ?= g++
AR      ?= ar
CROSS   ?= arm-none-eabi-
PREFIX  ?= /usr/local
BUILD   ?= build
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
SCENARIO ?= maps/fig9.json
GEN      := $(BUILD)/gen

# ---------------------------------------------------------------- flags
WARN     := -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Werror
TWARN    := -std=c11 -Wall -Wextra -Wshadow -Werror -Wno-unused-parameter
CPPFLAGS := -Iinclude -MMD -MP
HOST_OPT := -O2 -g
# ASan+UBSan, plus the two float checks -fsanitize=undefined leaves out: a float-to-int
# conversion out of range (float-cast-overflow) and x / 0.0f (float-divide-by-zero).
SAN      := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,float-cast-overflow,float-divide-by-zero \
            -fno-sanitize-recover=all
FW_ARCH  := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
FW_FLAGS := $(FW_ARCH) -Os -ffunction-sections -fdata-sections -fno-math-errno \
            -Wdouble-promotion -Wfloat-conversion -fstack-usage $(WARN)

CJSON_CFLAGS := -I/usr/include/cjson
TB_LIBS  := -lbox2d -lcjson -lOSMesa -lpng -lgif -lstdc++ -lm
# testbed: C11 and one C++ file (Box2D) behind a C header
TB_CFLAGS   := $(CPPFLAGS) -Itestbed $(CJSON_CFLAGS) $(TWARN) -D_POSIX_C_SOURCE=200809L
TB_CXXFLAGS := $(CPPFLAGS) -Itestbed -std=c++14 -Wall -Wextra -Werror

LIB_SRC  := $(sort $(wildcard src/*.c))
TB_SRC   := $(sort $(wildcard testbed/*.c))
TB_CXX   := $(sort $(wildcard testbed/*.cpp))
TB_MAIN  := testbed/main.c
TB_LIBSRC := $(filter-out $(TB_MAIN),$(TB_SRC))
# Unit tests: one cmocka program per module. test_tb_* also link the testbed objects.
UT_SRC   := $(sort $(wildcard tests/test_*.c))
UT_LIB   := $(filter-out tests/test_tb_%,$(UT_SRC))
UT_TB    := $(filter tests/test_tb_%,$(UT_SRC))

# ---------------------------------------------------------------- object trees
# One tree of objects per build, all made by the same pattern rules (lib_tree, tb_tree):
#   host: optimised library and testbed   test: library with NSPP_UNIT_TESTING
#   asan: the same under ASan+UBSan        fw:   Cortex-M4F cross build (library only)
LIB_CC_host := $(CC)
LIB_CC_test := $(CC)
LIB_CC_asan := $(CC)
LIB_CC_fw   := $(CROSS)gcc
LIB_AR_host := $(AR)
LIB_AR_test := $(AR)
LIB_AR_asan := $(AR)
LIB_AR_fw   := $(CROSS)ar
LIB_FLAGS_host = $(WARN) $(HOST_OPT)
LIB_FLAGS_test = -DNSPP_UNIT_TESTING $(WARN) $(HOST_OPT)
LIB_FLAGS_asan = -DNSPP_UNIT_TESTING $(WARN) $(SAN)
LIB_FLAGS_fw   = $(FW_FLAGS)
TB_OPT_host := $(HOST_OPT)
TB_OPT_test := $(HOST_OPT)
TB_OPT_asan := $(SAN)

# lib_tree T: src/*.c -> $(BUILD)/T/src/*.o -> $(BUILD)/T/libnspp.a
define lib_tree
$$(BUILD)/$(1)/src/%.o: src/%.c
	@mkdir -p $$(@D)
	$$(LIB_CC_$(1)) $$(CPPFLAGS) $$(LIB_FLAGS_$(1)) -c $$< -o $$@
$$(BUILD)/$(1)/libnspp.a: $$(LIB_SRC:%.c=$$(BUILD)/$(1)/%.o)
	@rm -f $$@; $$(LIB_AR_$(1)) rcs $$@ $$^
endef
# tb_tree T: testbed/*.c, testbed/*.cpp -> $(BUILD)/T/testbed/*.o
define tb_tree
$$(BUILD)/$(1)/testbed/%.o: testbed/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(TB_CFLAGS) $$(TB_OPT_$(1)) -c $$< -o $$@
$$(BUILD)/$(1)/testbed/%.o: testbed/%.cpp
	@mkdir -p $$(@D)
	$$(CXX) $$(TB_CXXFLAGS) $$(TB_OPT_$(1)) -c $$< -o $$@
endef
$(foreach t,host test asan fw,$(eval $(call lib_tree,$(t))))
$(foreach t,host test asan,$(eval $(call tb_tree,$(t))))

HOST_OBJ := $(LIB_SRC:%.c=$(BUILD)/host/%.o)
FW_OBJ   := $(LIB_SRC:%.c=$(BUILD)/fw/%.o)
TBH_OBJ  := $(TB_LIBSRC:%.c=$(BUILD)/host/%.o) $(TB_CXX:%.cpp=$(BUILD)/host/%.o)
TBT_OBJ  := $(TB_LIBSRC:%.c=$(BUILD)/test/%.o) $(TB_CXX:%.cpp=$(BUILD)/test/%.o)
TBA_OBJ  := $(TB_LIBSRC:%.c=$(BUILD)/asan/%.o) $(TB_CXX:%.cpp=$(BUILD)/asan/%.o)

.PHONY: all lib testbed check test unit unit-opt unit-asan asan-testbed asan-testbed-test firmware firmware-test bench fuzz \
        run install clean help deps deps-bench deps-fuzz
## the library and the testbed (the default goal)
all: lib testbed
## the host static library $(BUILD)/host/libnspp.a
lib: $(BUILD)/host/libnspp.a

# ---------------------------------------------------------------- testbed
$(BUILD)/testbed: $(BUILD)/host/testbed/main.o $(TBH_OBJ) $(BUILD)/host/libnspp.a
	$(CXX) -o $@ $^ $(TB_LIBS)
## the Box2D scenario runner $(BUILD)/testbed
testbed: $(BUILD)/testbed

# `make testbed-warehouse`: the same program at WAREHOUSE_CAPS (below) for the generated
# warehouse floors beyond the defaults (maps/warehouse_2000_* and larger, docs/scale.md);
# each robot's agent then takes about 9.9 MB of address space, of which the agents after
# the first write a window's part (docs/scale.md#memory-per-agent). Up to 128 robots
# (maps/circle128.json, tools/gen_warehouse.sh 8000 128).
WH_ROBOTS := -DNSPP_MAX_ROBOTS=128
LIB_CC_wh := $(CC)
LIB_AR_wh := $(AR)
LIB_FLAGS_wh = $(WAREHOUSE_CAPS) $(WH_ROBOTS) $(WARN) $(HOST_OPT)
TB_OPT_wh = $(WAREHOUSE_CAPS) $(WH_ROBOTS) $(HOST_OPT)
$(eval $(call lib_tree,wh))
$(eval $(call tb_tree,wh))
$(BUILD)/testbed-warehouse: $(BUILD)/wh/testbed/main.o $(TB_LIBSRC:%.c=$(BUILD)/wh/%.o) $(TB_CXX:%.cpp=$(BUILD)/wh/%.o) \
                            $(BUILD)/wh/libnspp.a
	$(CXX) -o $@ $^ $(TB_LIBS)
## the testbed at the warehouse capacities (WAREHOUSE_CAPS), $(BUILD)/testbed-warehouse, for maps/warehouse_*.json
testbed-warehouse: $(BUILD)/testbed-warehouse
.PHONY: testbed-warehouse

# ---------------------------------------------------------------- testbed under ASan+UBSan
# `make asan-testbed`: the testbed program itself under $(SAN) (library without
# NSPP_UNIT_TESTING, as it ships), for tests/asan_testbed.sh: the bad-scenario corpus,
# hostile sweep and merge arguments, and a small sweep with pictures. LeakSanitizer
# reads tests/lsan_osmesa.supp (libOSMesa's own leak per rendering context).
ASANTB_LIB := $(LIB_SRC:%.c=$(BUILD)/asan-tb/%.o)
$(BUILD)/asan-tb/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(WARN) $(SAN) -c $< -o $@
$(BUILD)/testbed-asan: $(BUILD)/asan/testbed/main.o $(TBA_OBJ) $(ASANTB_LIB)
	$(CXX) $(SAN) -o $@ $^ $(TB_LIBS)
## the testbed itself under ASan+UBSan, $(BUILD)/testbed-asan
asan-testbed: $(BUILD)/testbed-asan
## tests/asan_testbed.sh: the bad-scenario corpus, hostile sweep/merge arguments and a small sweep on the ASan testbed
asan-testbed-test: asan-testbed
	@BUILD=$(BUILD) tests/run_tests.sh "asan-testbed" tests/asan_testbed.sh

# ---------------------------------------------------------------- maps in C
# The paper's maps in the C form the planner tests, bench_planner and the firmware image
# use, generated from maps/*.json at build time by tools/gen_maps.c (cJSON) into
# $(GEN): maps/NAME.h per map (obstacles), paper_maps.h (the table of maps and their
# robots' legs). test_tb_loader checks the testbed's loader reads the same maps.
PM_MAPS    := fig12a fig12b fig12c fig12d fig9
PM_HEADERS := $(GEN)/paper_maps.h $(PM_MAPS:%=$(GEN)/maps/%.h)
$(BUILD)/tools/gen_maps: tools/gen_maps.c
	@mkdir -p $(@D)
	$(CC) $(CJSON_CFLAGS) $(TWARN) -O1 $< -o $@ -lcjson
$(GEN)/maps/%.h: maps/%.json $(BUILD)/tools/gen_maps
	@mkdir -p $(@D)
	$(BUILD)/tools/gen_maps map $@ $<
$(GEN)/paper_maps.h: $(PM_MAPS:%=maps/%.json) $(PM_MAPS:%=$(GEN)/maps/%.h) $(BUILD)/tools/gen_maps
	$(BUILD)/tools/gen_maps table $@ $(PM_MAPS:%=maps/%.json)
## the paper's maps in C ($(GEN)/paper_maps.h, $(GEN)/maps/*.h) from maps/*.json
maps-c: $(PM_HEADERS)
.PHONY: maps-c

# ---------------------------------------------------------------- unit tests
UT_CFLAGS := $(CPPFLAGS) -Itestbed -Itests -Itools -I$(GEN) $(CJSON_CFLAGS) -DNSPP_UNIT_TESTING $(TWARN) -D_POSIX_C_SOURCE=200809L
$(BUILD)/test/tests/%: tests/%.c $(BUILD)/test/libnspp.a
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(HOST_OPT) $< -o $@ $(BUILD)/test/libnspp.a -lcmocka -lm
$(BUILD)/asan/tests/%: tests/%.c $(BUILD)/asan/libnspp.a
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(SAN) $< -o $@ $(BUILD)/asan/libnspp.a -lcmocka -lm
$(UT_TB:tests/%.c=$(BUILD)/test/tests/%): $(BUILD)/test/tests/test_tb_%: tests/test_tb_%.c $(TBT_OBJ) $(BUILD)/test/libnspp.a
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(HOST_OPT) -MT $@ -c $< -o $@.o
	$(CXX) $(HOST_OPT) -o $@ $@.o $(TBT_OBJ) $(BUILD)/test/libnspp.a -lcmocka $(TB_LIBS)
$(UT_TB:tests/%.c=$(BUILD)/asan/tests/%): $(BUILD)/asan/tests/test_tb_%: tests/test_tb_%.c $(TBA_OBJ) $(BUILD)/asan/libnspp.a
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(SAN) -MT $@ -c $< -o $@.o
	$(CXX) $(SAN) -o $@ $@.o $(TBA_OBJ) $(BUILD)/asan/libnspp.a -lcmocka $(TB_LIBS)

UT_OPT_BIN  := $(UT_SRC:tests/%.c=$(BUILD)/test/tests/%)
UT_ASAN_BIN := $(UT_SRC:tests/%.c=$(BUILD)/asan/tests/%)
$(foreach t,test_planner test_tb_loader test_planner_warehouse test_roadmap test_roadmap_warehouse test_floor test_floor_warehouse,$(BUILD)/test/tests/$(t) $(BUILD)/asan/tests/$(t)): $(PM_HEADERS)

# test_voronoi again in three more builds of the Voronoi sources (src/voronoi.c and the
# phases it includes from src/voronoi/, each on its own objects;
# docs/voronoi-internals.md): _narrow, the firmware's shipped
# arithmetic (NSPP_VORONOI_WIDE 0: 32-bit keys and predicates); _checked, the host's with
# the self-checks (NSPP_VORONOI_CHECKS: every proved bound and fast decision asserted
# against the exact one, and the test knobs) and the portable 128-bit type; and
# _narrow_checked, the firmware's with the self-checks. The plain test_voronoi links the
# library as shipped. Tests that need wide spans or the knobs skip where they cannot run.
VORONOI_SRC := $(sort $(wildcard src/voronoi*.c)) src/types.c
VORONOI_VARIANTS := narrow checked narrow_checked
VOR_FLAGS_narrow         := -DNSPP_VORONOI_WIDE=0
VOR_FLAGS_checked        := -DNSPP_VORONOI_CHECKS=1 -DNSPP_VORONOI_NATIVE_INT128=0
VOR_FLAGS_narrow_checked := -DNSPP_VORONOI_WIDE=0 -DNSPP_VORONOI_CHECKS=1
define VORONOI_VARIANT
$(BUILD)/test/vor_$(1)/%.o: src/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(CPPFLAGS) -DNSPP_UNIT_TESTING $$(VOR_FLAGS_$(1)) $$(WARN) $$(HOST_OPT) -c $$< -o $$@
$(BUILD)/asan/vor_$(1)/%.o: src/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(CPPFLAGS) -DNSPP_UNIT_TESTING $$(VOR_FLAGS_$(1)) $$(WARN) $$(SAN) -c $$< -o $$@
$(BUILD)/test/tests/test_voronoi_$(1): tests/test_voronoi.c $(VORONOI_SRC:src/%.c=$(BUILD)/test/vor_$(1)/%.o)
	@mkdir -p $$(@D)
	$$(CC) $$(UT_CFLAGS) $$(VOR_FLAGS_$(1)) $$(HOST_OPT) $$(filter %.c %.o,$$^) -o $$@ -lcmocka -lm
$(BUILD)/asan/tests/test_voronoi_$(1): tests/test_voronoi.c $(VORONOI_SRC:src/%.c=$(BUILD)/asan/vor_$(1)/%.o)
	@mkdir -p $$(@D)
	$$(CC) $$(UT_CFLAGS) $$(VOR_FLAGS_$(1)) $$(SAN) $$(filter %.c %.o,$$^) -o $$@ -lcmocka -lm
UT_OPT_BIN  += $(BUILD)/test/tests/test_voronoi_$(1)
UT_ASAN_BIN += $(BUILD)/asan/tests/test_voronoi_$(1)
endef
$(foreach v,$(VORONOI_VARIANTS),$(eval $(call VORONOI_VARIANT,$(v))))
# test_agent and test_msg once more with NSPP_MAX_ROBOTS 256 (robot sets are bitsets of
# several words, peer tables of 256), on their own library objects.
WIDE_ROBOTS := -DNSPP_MAX_ROBOTS=256
$(BUILD)/test/robots256/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DNSPP_UNIT_TESTING $(WIDE_ROBOTS) $(WARN) $(HOST_OPT) -c $< -o $@
$(BUILD)/asan/robots256/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DNSPP_UNIT_TESTING $(WIDE_ROBOTS) $(WARN) $(SAN) -c $< -o $@
$(BUILD)/test/tests/%_robots256: tests/%.c $(LIB_SRC:src/%.c=$(BUILD)/test/robots256/%.o)
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(WIDE_ROBOTS) $(HOST_OPT) $(filter %.c %.o,$^) -o $@ -lcmocka -lm
$(BUILD)/asan/tests/%_robots256: tests/%.c $(LIB_SRC:src/%.c=$(BUILD)/asan/robots256/%.o)
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(WIDE_ROBOTS) $(SAN) $(filter %.c %.o,$^) -o $@ -lcmocka -lm
UT_OPT_BIN  += $(BUILD)/test/tests/test_agent_robots256 $(BUILD)/test/tests/test_msg_robots256
UT_ASAN_BIN += $(BUILD)/asan/tests/test_agent_robots256 $(BUILD)/asan/tests/test_msg_robots256
# Warehouse floors (docs/scale.md) need more than the config.h defaults, and every agent
# owns its planner (about 9.9 MB each at these values against 0.2 MB at the defaults), so
# they are explicit build variants: WAREHOUSE_CAPS hold an 8 000 x 8 000 px floor's 14 848
# static sites in one diagram and a 10 000 px floor's racks and grid. test_scale and
# test_planner once more as test_planner_warehouse (its warehouse-floor test runs only
# there) are built at them, with NSPP_MAX_ROBOTS 32 (test_scale's fleets), on their own
# library objects; bench-scale (bench/scale.mk) and `make testbed-warehouse` use them too.
# NSPP_GRID_LAYERS 1: the planner never draws in the grid's dynamic layer (its disks are
# tested exactly), so the warehouse builds keep the static one only (786 KB per agent).
WAREHOUSE_CAPS := -DNSPP_MAX_SITES=16384 -DNSPP_MAX_OBSTACLES=2048 -DNSPP_GRID_MAX_CELLS=6291456 -DNSPP_GRID_LAYERS=1
WH_TEST := $(WAREHOUSE_CAPS) -DNSPP_MAX_ROBOTS=32
# make does not track flags: the objects built with WAREHOUSE_CAPS depend on a file that
# holds its value (and WH_ROBOTS and WH_TEST), rewritten only when it changes, so a new value
# rebuilds them all (a mix of old and new objects fails nspp_*_init with NSPP_ERR_CONFIG).
WH_CAPS_FILE := $(BUILD)/warehouse_caps.txt
WH_CAPS_KEY := $(WAREHOUSE_CAPS) $(WH_ROBOTS) | $(WH_TEST)
$(shell mkdir -p $(BUILD) && { [ "$$(cat $(WH_CAPS_FILE) 2>/dev/null)" = '$(WH_CAPS_KEY)' ] || \
    echo '$(WH_CAPS_KEY)' > $(WH_CAPS_FILE); })
$(LIB_SRC:src/%.c=$(BUILD)/test/warehouse/%.o) $(LIB_SRC:src/%.c=$(BUILD)/asan/warehouse/%.o): $(WH_CAPS_FILE)
$(patsubst %.c,$(BUILD)/wh/%.o,$(LIB_SRC) $(TB_LIBSRC) $(TB_MAIN)) $(TB_CXX:%.cpp=$(BUILD)/wh/%.o): $(WH_CAPS_FILE)
$(BUILD)/test/warehouse/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DNSPP_UNIT_TESTING $(WH_TEST) $(WARN) $(HOST_OPT) -c $< -o $@
$(BUILD)/asan/warehouse/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DNSPP_UNIT_TESTING $(WH_TEST) $(WARN) $(SAN) -c $< -o $@
$(BUILD)/test/tests/test_scale: tests/test_scale.c $(LIB_SRC:src/%.c=$(BUILD)/test/warehouse/%.o)
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(WH_TEST) $(HOST_OPT) $(filter %.c %.o,$^) -o $@ -lcmocka -lm
$(BUILD)/asan/tests/test_scale: tests/test_scale.c $(LIB_SRC:src/%.c=$(BUILD)/asan/warehouse/%.o)
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(WH_TEST) $(SAN) $(filter %.c %.o,$^) -o $@ -lcmocka -lm
$(BUILD)/test/tests/%_warehouse: tests/%.c $(LIB_SRC:src/%.c=$(BUILD)/test/warehouse/%.o)
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(WH_TEST) $(HOST_OPT) $(filter %.c %.o,$^) -o $@ -lcmocka -lm
$(BUILD)/asan/tests/%_warehouse: tests/%.c $(LIB_SRC:src/%.c=$(BUILD)/asan/warehouse/%.o)
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(WH_TEST) $(SAN) $(filter %.c %.o,$^) -o $@ -lcmocka -lm
UT_OPT_BIN  += $(BUILD)/test/tests/test_planner_warehouse $(BUILD)/test/tests/test_roadmap_warehouse $(BUILD)/test/tests/test_floor_warehouse
UT_ASAN_BIN += $(BUILD)/asan/tests/test_planner_warehouse $(BUILD)/asan/tests/test_roadmap_warehouse $(BUILD)/asan/tests/test_floor_warehouse

# The libFuzzer targets of tests/fuzz/ replayed by gcc under $(SAN) over their seeds and
# fixed variants of them (tests/fuzz/replay.c): `make fuzz` needs clang and is not in
# `make test`, so this keeps every target building against today's code and its oracles
# holding on the seeds. Seeds: tests/fuzz/corpus/<target>/ and the reproducers
# tests/data/fuzz_<target>_*; the scenario loader's maps/ and tests/data/ (as
# tests/fuzz/run_fuzz.sh gives them).
FZR_TARGETS := $(patsubst tests/fuzz/fuzz_%.c,%,$(sort $(wildcard tests/fuzz/fuzz_*.c)))
fzr_dirs = $(if $(filter scenario,$(1)),"maps"$(,)"tests/data","tests/fuzz/corpus/$(1)"$(foreach f,$(wildcard tests/data/fuzz_$(1)_*),$(,)"$(f)"))
, := ,
$(BUILD)/asan/tests/fuzz_replay_%: tests/fuzz/fuzz_%.c tests/fuzz/replay.c $(TBA_OBJ) $(BUILD)/asan/libnspp.a
	@mkdir -p $(@D)
	$(CC) $(UT_CFLAGS) $(SAN) -DREPLAY_TARGET='"$*"' -DREPLAY_DIRS='$(call fzr_dirs,$*)' -c tests/fuzz/replay.c -o $@.replay.o
	$(CC) $(UT_CFLAGS) $(SAN) -c $< -o $@.o
	$(CXX) $(SAN) -o $@ $@.o $@.replay.o $(TBA_OBJ) $(BUILD)/asan/libnspp.a -lcmocka $(TB_LIBS)
UT_ASAN_BIN += $(FZR_TARGETS:%=$(BUILD)/asan/tests/fuzz_replay_%)
.SECONDARY: $(UT_OPT_BIN) $(UT_ASAN_BIN)

## the unit tests built optimised ($(BUILD)/test), with their tally
unit-opt: $(UT_OPT_BIN)
	@tests/run_tests.sh "optimised" $(UT_OPT_BIN)
## the unit tests under ASan+UBSan ($(BUILD)/asan), with their tally
unit-asan: $(UT_ASAN_BIN)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	  tests/run_tests.sh "asan+ubsan" $(UT_ASAN_BIN)
## unit-opt and unit-asan
unit: unit-opt unit-asan

## every test (both unit-test builds, the ASan testbed, firmware, firmware-test, test-install), one closing tally; installs nothing
check:
	@rm -f $(BUILD)/results/*.tally
	@$(MAKE) --no-print-directory -j$(JOBS) $(UT_OPT_BIN) $(UT_ASAN_BIN) testbed asan-testbed
	@$(MAKE) --no-print-directory unit-opt
	@$(MAKE) --no-print-directory unit-asan
	@$(MAKE) --no-print-directory asan-testbed-test
	@$(MAKE) --no-print-directory firmware
	@$(MAKE) --no-print-directory firmware-test
	@$(MAKE) --no-print-directory test-install
	@tests/run_tests.sh --total
## deps (installs the missing Debian packages as root), then check
test: deps
	@$(MAKE) --no-print-directory check

# ---------------------------------------------------------------- firmware
FW_FORBIDDEN := malloc calloc realloc free printf fprintf sprintf snprintf vprintf puts putchar \
                fopen fclose fwrite fread fputs fputc exit abort _sbrk sbrk
## Cortex-M4F build: size table, forbidden and soft-double symbols, the shipped image's budget
firmware: $(BUILD)/fw/libnspp.a
	@firmware/fw_report.sh $(BUILD)/fw/libnspp.a "$(FW_FORBIDDEN)"

# A bench part NAME prints its table and writes the same text into its section of
# docs/benchmarks.md (between <!-- bench:NAME --> and <!-- /bench:NAME -->, by
# tools/bench_section.sh), so no figure there is copied by hand; its recipe is the rule
# NAME-table, which only prints. With variables given on the command line (another
# BUILD, other flags) the figures are not the documented configuration's: the section is
# then left as it is.
BENCH_DOC := docs/benchmarks.md
define bench_doc
	@mkdir -p $(BUILD)/bench; set -o pipefail; \
	  $(MAKE) -s --no-print-directory $(1)-table 2>&1 | tee $(BUILD)/bench/$(1).txt
	@$(if $(strip $(MAKEOVERRIDES)),echo "$(1): $(BENCH_DOC) left as it is (variables given on the command line)",\
	  tools/bench_section.sh $(BENCH_DOC) $(1) "make $(1)" < $(BUILD)/bench/$(1).txt)
endef

# `make bench` is the sum of the bench:: rules of firmware/*.mk and bench/*.mk; double-colon
# rules run in the order they appear, so the set-up goes first.
## every benchmark (the bench-* parts in order), each writing its section of docs/benchmarks.md
bench:: deps deps-bench
	@true

# Cortex-M4F image, its unit tests under QEMU and its bench (see firmware/).
-include $(wildcard firmware/*.mk)
## the core unit tests built for the Cortex-M4F, run in QEMU (mps2-an386)
firmware-test::
	@true

# ---------------------------------------------------------------- bench
# (the set-up rule `bench:: deps deps-bench` comes first, before the fragments)
-include $(wildcard bench/*.mk)

# ---------------------------------------------------------------- fuzz
# libFuzzer targets (clang): defined in tests/fuzz/fuzz.mk.
-include $(wildcard tests/fuzz/*.mk)
## libFuzzer runs (clang) of the scenario loader, Voronoi, geometry and planner, FUZZ_SECONDS each
fuzz:: deps deps-fuzz
	@true

# ---------------------------------------------------------------- cluster
# `make cluster-test` (not part of `make test`: it installs slurm-wlm and munge and
# starts daemons): a one-node Slurm cluster in a temporary directory runs
# tools/sweep.sbatch and a 0-based array job script, GNU parallel runs
# tools/sweep-parallel.sh; every merge must equal the unsharded sweep byte for byte.
# docs/cluster.md. `make test` covers the parallel script locally (test_tb_sweep).
DEB_PKGS += parallel
.PHONY: cluster-test
## a real one-node Slurm cluster and GNU parallel run sharded sweeps; merges = unsharded runs
cluster-test: deps testbed
	@tests/cluster/slurm-test.sh

# ---------------------------------------------------------------- run
## deps, then the testbed on $(SCENARIO): summary, frames in $(BUILD)/frames, $(BUILD)/run.json, $(BUILD)/run.gif, $(BUILD)/run.jsonl
run: deps testbed
	@$(BUILD)/testbed $(SCENARIO) --frames $(BUILD)/frames --json $(BUILD)/run.json \
	  --anim $(BUILD)/run.gif --events $(BUILD)/run.jsonl

# ---------------------------------------------------------------- install (docs/integrating.md)
# `make install`: libnspp.a, the headers (config.h with the archive's configuration baked
# in), nspp.pc, the CMake package nspp::nspp and the testbed under $(DESTDIR)$(PREFIX);
# `make install-firmware`: the Cortex-M4F archive at the firmware capacities
# (firmware/nspp_fw_config.h) as the package nspp-cortex-m4f; `make uninstall` removes
# what both installed (share/nspp/*.manifest). `make test-install` checks all three.
NSPP_VERSION := 0.1.0
FW_PKG       := nspp-cortex-m4f
export PREFIX DESTDIR
## the library, the headers (config.h with the build's configuration baked in), nspp.pc, the CMake package nspp::nspp and the testbed under DESTDIR/PREFIX ($(PREFIX))
install: lib testbed
	@tools/nspp_install.sh install nspp $(BUILD)/host/libnspp.a nm "" $(NSPP_VERSION) \
	  $(BUILD)/testbed
## the Cortex-M4F archive at the firmware capacities as the package nspp-cortex-m4f (its own .pc and CMake package)
install-firmware: $(BUILD)/fwcfg/libnspp.a
	@tools/nspp_install.sh install $(FW_PKG) $(BUILD)/fwcfg/libnspp.a $(CROSS)nm "$(FW_ARCH)" $(NSPP_VERSION)
## remove exactly what install and install-firmware installed (share/nspp/*.manifest)
uninstall:
	@tools/nspp_install.sh uninstall
## install into a temporary prefix, build the README example via pkg-config, CMake and the ARM cross build, check mismatches fail as documented
test-install: lib testbed $(BUILD)/fwcfg/libnspp.a
	@MAKE="$(MAKE)" BUILD="$(BUILD)" CC="$(CC)" CROSS="$(CROSS)" tests/run_tests.sh install tests/install/run.sh
.PHONY: install-firmware uninstall test-install

## remove $(BUILD)/
clean:
	rm -rf $(BUILD)

# ---------------------------------------------------------------- set-up
DEB_PKGS        := gcc g++ make libbox2d-dev libcjson-dev libosmesa6-dev libcmocka-dev libpng-dev libgif-dev \
                   gcc-arm-none-eabi libnewlib-arm-none-eabi pkg-config cmake
DEB_PKGS_NOREC  := qemu-system-arm
DEB_PKGS_BENCH  := valgrind time
DEB_PKGS_FUZZ   := clang
## the Debian packages of build and tests: installs the missing ones as root, else prints the apt-get line
deps:
	@tests/deps.sh "$(DEB_PKGS)" "$(DEB_PKGS_NOREC)"
## the same for the benchmarks' packages (valgrind, time)
deps-bench:
	@tests/deps.sh "$(DEB_PKGS_BENCH)" ""
## the same for the fuzzers' package (clang)
deps-fuzz:
	@tests/deps.sh "$(DEB_PKGS_FUZZ)" ""

## this list: every target, from the `## ` line above its rule
help:
	@BUILD=$(BUILD) PREFIX=$(PREFIX) SCENARIO=$(SCENARIO) FUZZ_SECONDS=$(FUZZ_SECONDS) \
	  tools/make_help.sh $(MAKE) $(MAKEFILE_LIST)

-include $(wildcard $(BUILD)/*/*.d $(BUILD)/*/*/*.d $(BUILD)/*/*/*/*.d)
