# Cortex-M4F firmware image and unit tests under QEMU (mps2-an386). Included by the
# Makefile (`-include firmware/*.mk`). See docs/firmware.md.
#
#   make firmware        archive size table, forbidden/soft-double symbols, image budget
#                        table (text/data/bss/stack, workspaces, worst-case stack) of the
#                        paper image and of the real-floor image
#   make firmware-test   the core unit tests built for Cortex-M4F, run in QEMU
#   make bench           (firmware/bench.mk) instructions per replan under -icount

FW_DIR    := firmware
FW_B      := $(BUILD)/fwimg
FW_QEMU   ?= qemu-system-arm
FW_QEMU_ARGS := -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
                -semihosting-config enable=on,target=native
# Wall-clock limit per test image: the longest (test_agent, test_voronoi) take 10-15 s of
# CPU but up to 100 s on a loaded 2-core machine.
FW_TIMEOUT ?= 120
FW_TEST_JOBS ?= 2

# Call graphs with stack sizes (.ci beside every .o) for the worst-case stack analysis.
# An object built before this flag existed has no .ci: rebuild it (same code).
FW_FLAGS += -fcallgraph-info=su

# Code-size flags for every firmware build (archives, images, harness): without them the
# shipped image (make firmware, LTO) does not fit its 32 KiB of flash. None changes
# floating-point semantics, so the plans are the same bit for bit.
#   -fno-tree-loop-distribute-patterns  keeps small clear/copy loops as loops instead of
#       memset/memmove calls (memmove is then not linked at all)
#   -fno-schedule-insns2  no post-reload scheduling: on the in-order Cortex-M4 it only
#       hides a few load-use stalls and costs registers and code
#   -fno-ipa-modref  no mod/ref-driven specialisation across the LTO image
# (-fno-move-loop-invariants would save a little more flash but costs instructions in
# every replan.) Objects do not rebuild when these change: compare in a fresh BUILD
# directory, `make BUILD=build-nosz FW_SIZE_FLAGS= firmware bench-fw`.
FW_SIZE_FLAGS ?= -fno-tree-loop-distribute-patterns -fno-schedule-insns2 -fno-ipa-modref
FW_FLAGS += $(FW_SIZE_FLAGS)

# Speed flags of single modules (compare with make bench-fw and make firmware).
#   -fno-if-conversion -fno-if-conversion2 on voronoi.c and grid.c: GCC's if-conversion
#       turns short branches of the sweep and of the grid walk into IT blocks, whose
#       skipped instructions still execute (a cycle each on the M4, an instruction under
#       QEMU's -icount); on these two modules that costs more instructions per replan
#       than the few bytes of flash it saves; on gvd, graph, shortcut, planner and fleet
#       it does not. (-O2 for the two modules would cost kilobytes the flash budget
#       does not have.)
# `make BUILD=build-nosp FW_SPEED_FLAGS= firmware bench-fw` builds without them.
FW_SPEED_FLAGS ?= -fno-if-conversion -fno-if-conversion2
FW_SPEED_MODULES := $(patsubst src/%.c,%,$(wildcard src/voronoi*.c)) grid
$(foreach d,fw fwcfg fwlto $(FW_CONFIGS:%=fwcfg%) $(FW_CONFIGS:%=fwlto%),$(foreach m,$(FW_SPEED_MODULES),$(eval $$(BUILD)/$(d)/src/$(m).o: FW_FLAGS += $$(FW_SPEED_FLAGS))))
$(foreach m,$(FW_SPEED_MODULES),$(eval $$(BUILD)/fw/src/$(m).ci: FW_FLAGS += $$(FW_SPEED_FLAGS)))
FW_CI    := $(FW_OBJ:.o=.ci)
$(BUILD)/fw/src/%.ci: src/%.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(CPPFLAGS) $(FW_FLAGS) -c $< -o $(@:.ci=.o)

# Harness and test code: same target flags, test-style warnings.
FW_HCFLAGS := $(FW_ARCH) -Os -g -ffunction-sections -fdata-sections -fno-math-errno $(FW_SIZE_FLAGS) \
              -std=c11 -Wall -Wextra -Wshadow -Wdouble-promotion -Wfloat-conversion -Werror \
              -Iinclude -I$(FW_DIR) -I$(GEN) -MMD -MP
FW_LDFLAGS := $(FW_ARCH) -nostartfiles --specs=nano.specs --specs=nosys.specs \
              -T $(FW_DIR)/mps2_an386.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments
FW_LDLIBS  := -lm -lc -lgcc
FW_HARNESS := $(FW_B)/startup.o $(FW_B)/fw_io.o $(FW_B)/fw_test.o

$(FW_B)/%.o: $(FW_DIR)/%.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) -c $< -o $@

# ---------------------------------------------------------------- images
# Two image configurations, each a config header in firmware/ and a suffix on its files:
#   ""     nspp_fw_config.h       the paper image (32 KiB flash): the real-floor switches off
#   _real  nspp_fw_real_config.h  the real-floor image (64 KiB flash part class, see
#          docs/firmware.md): the same capacities, every real-floor switch on
# FW_IMAGE_RULES makes, per configuration (suffix S):
#   $(BUILD)/fwcfgS/libnspp.a  the library at that configuration (the stack analysis reads
#                              its .ci call graphs; make firmware-test links the *_fwcfgS tests)
#   $(BUILD)/fwltoS/libnspp.a  the same built with -flto -ffat-lto-objects
#   nspp_fwS.elf        the image (app.c, startup without the bench code): the flash and RAM
#                       budgets are measured on it; linked with -flto against the LTO archive
#                       (FW_LTO=0 links the plain archive instead)
#   nspp_fwS_nolto.elf  the same without LTO: the flash-by-origin split comes from its map
#                       (an LTO map files all code under the link-time objects)
#   nspp_fw_benchS.elf  the bench image (main.c: instruction counter, profiler, painted stack
#                       per entry point); make bench-fw runs it, make firmware reads its
#                       painted stack
#   nspp_fw_benchS_lto.elf  the same bench linked the way the image is (LTO over the
#                       library): make bench-fw reports its replan and tick too
#   sizes-fwS.o         the workspace sizes at that configuration
FW_LTO ?= 1
# The LTO link of the images and of the LTO bench images. -fipa-pta (points-to analysis
# over the whole image) takes 48 B off the paper image and a few hundred instructions off
# its tick; the bench image's output (plan, path, statistics) is the same byte for byte.
FW_LTO_LINK := -flto -Os $(FW_SIZE_FLAGS) -fipa-pta
FW_APP_LTO := $(if $(filter 1,$(FW_LTO)),$(FW_LTO_LINK),)
FW_CONFIGS := _real
define FW_IMAGE_RULES
FWCFG_HDR$(1) := $(FW_DIR)/$(2) $(FW_DIR)/nspp_fw_config.h
FWCFG_DEF$(1) := -I$(FW_DIR) -DNSPP_USER_CONFIG='"$(2)"'
$(BUILD)/fwcfg$(1)/src/%.o: src/%.c $$(FWCFG_HDR$(1))
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(CPPFLAGS) $$(FWCFG_DEF$(1)) $$(FW_FLAGS) -c $$< -o $$@
$(BUILD)/fwcfg$(1)/libnspp.a: $$(LIB_SRC:%.c=$(BUILD)/fwcfg$(1)/%.o)
	@rm -f $$@; $$(CROSS)ar rcs $$@ $$^
$(BUILD)/fwlto$(1)/src/%.o: src/%.c $$(FWCFG_HDR$(1))
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(CPPFLAGS) $$(FWCFG_DEF$(1)) $$(filter-out -fcallgraph-info=su -fstack-usage,$$(FW_FLAGS)) \
	  -flto -ffat-lto-objects -c $$< -o $$@
$(BUILD)/fwlto$(1)/libnspp.a: $$(LIB_SRC:%.c=$(BUILD)/fwlto$(1)/%.o)
	@rm -f $$@; $$(CROSS)gcc-ar rcs $$@ $$^
FW_APP_LIB$(1) := $$(if $$(filter 1,$$(FW_LTO)),$(BUILD)/fwlto$(1)/libnspp.a,$(BUILD)/fwcfg$(1)/libnspp.a)
FW_APP_OBJ$(1) := $$(if $$(filter 1,$$(FW_LTO)),$(FW_B)/app-lto$(1).o,$(FW_B)/app-nolto$(1).o)

$(FW_B)/app-lto$(1).o $(FW_B)/app-nolto$(1).o $(FW_B)/main$(1).o: $(GEN)/maps/fig12b.h $(FW_DIR)/scenario.h $$(FWCFG_HDR$(1))
$(FW_B)/app-lto$(1).o: $(FW_DIR)/app.c
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(FW_HCFLAGS) -flto $$(FWCFG_DEF$(1)) -c $$< -o $$@
$(FW_B)/app-nolto$(1).o: $(FW_DIR)/app.c
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(FW_HCFLAGS) $$(FWCFG_DEF$(1)) -c $$< -o $$@
$(FW_B)/main$(1).o: $(FW_DIR)/main.c $(FW_DIR)/fw_measure.h
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(FW_HCFLAGS) $$(FWCFG_DEF$(1)) -c $$< -o $$@
$(FW_B)/nspp_fw$(1).elf: $$(FW_APP_OBJ$(1)) $(FW_B)/startup-min.o $(FW_B)/fw_io.o $$(FW_APP_LIB$(1)) $(FW_DIR)/mps2_an386.ld $(FW_B)/lto-$$(FW_LTO).stamp
	$$(CROSS)gcc $$(FW_LDFLAGS) $$(FW_APP_LTO) -Wl,-Map=$$@.map -o $$@ $$(FW_APP_OBJ$(1)) $(FW_B)/startup-min.o \
	  $(FW_B)/fw_io.o $$(FW_APP_LIB$(1)) $$(FW_LDLIBS)
$(FW_B)/nspp_fw$(1)_nolto.elf: $(FW_B)/app-nolto$(1).o $(FW_B)/startup-min.o $(FW_B)/fw_io.o $(BUILD)/fwcfg$(1)/libnspp.a $(FW_DIR)/mps2_an386.ld
	$$(CROSS)gcc $$(FW_LDFLAGS) -Wl,-Map=$$@.map -o $$@ $$(filter %.o %.a,$$^) $$(FW_LDLIBS)
$(FW_B)/nspp_fw_bench$(1).elf: $(FW_B)/main$(1).o $$(FW_HARNESS) $(BUILD)/fwcfg$(1)/libnspp.a $(FW_DIR)/mps2_an386.ld
	$$(CROSS)gcc $$(FW_LDFLAGS) -Wl,-Map=$$@.map -o $$@ $$(filter %.o %.a,$$^) $$(FW_LDLIBS)
$(FW_B)/nspp_fw_bench$(1)_lto.elf: $(FW_B)/main$(1).o $$(FW_HARNESS) $(BUILD)/fwlto$(1)/libnspp.a $(FW_DIR)/mps2_an386.ld
	$$(CROSS)gcc $$(FW_LDFLAGS) $$(FW_LTO_LINK) -o $$@ $$(filter %.o %.a,$$^) $$(FW_LDLIBS)
$(FW_B)/sizes-fw$(1).o: $(FW_DIR)/sizes.c $$(FWCFG_HDR$(1))
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(FW_HCFLAGS) $$(FWCFG_DEF$(1)) -c $$< -o $$@
$(FW_B)/tests/test_%_fwcfg$(1).o: tests/test_%.c $$(FWCFG_HDR$(1))
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(FWT_CFLAGS) $$(FWCFG_DEF$(1)) -c $$< -o $$@
$(FW_B)/tests/test_%_fwcfg$(1).elf: $(FW_B)/tests/test_%_fwcfg$(1).o $$(FW_HARNESS) $(BUILD)/fwcfg$(1)/libnspp.a $(FW_DIR)/mps2_an386.ld
	$$(CROSS)gcc $$(FWT_LDFLAGS) -Wl,-Map=$$@.map -o $$@ $$(filter %.o %.a,$$^) $$(FW_LDLIBS)
endef
$(eval $(call FW_IMAGE_RULES,,nspp_fw_config.h))
$(eval $(call FW_IMAGE_RULES,_real,nspp_fw_real_config.h))

$(FW_B)/startup-min.o: $(FW_DIR)/startup.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) -DFW_MINIMAL -c $< -o $@
$(FW_B)/lto-$(FW_LTO).stamp:
	@mkdir -p $(@D); rm -f $(FW_B)/lto-*.stamp; touch $@

# Workspace sizes at config.h defaults (nm -S of arrays sized by sizeof: nothing has to run).
$(FW_B)/sizes-default.o: $(FW_DIR)/sizes.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) -c $< -o $@

FW_IMAGE_FILES = $(FW_B)/nspp_fw$(1).elf $(FW_B)/nspp_fw$(1)_nolto.elf $(FW_B)/nspp_fw_bench$(1).elf $(FW_B)/sizes-fw$(1).o $(BUILD)/fwcfg$(1)/libnspp.a
firmware: $(FW_B)/sizes-default.o $(FW_CI) $(call FW_IMAGE_FILES,) $(call FW_IMAGE_FILES,_real)
firmware: export FW_IMAGE := $(FW_B)/nspp_fw.elf
firmware: export FW_BENCH_IMAGE := $(FW_B)/nspp_fw_bench.elf
firmware: export FW_IMAGE_NOLTO := $(FW_B)/nspp_fw_nolto.elf
firmware: export FW_SIZES := $(FW_B)/sizes-default.o $(FW_B)/sizes-fw.o
firmware: export FW_CFGLIB := $(BUILD)/fwcfg/libnspp.a
# The real-floor image: the report runs its image part again on these (firmware/fw_report.sh).
firmware: export FW_REAL_IMAGE := $(FW_B)/nspp_fw_real.elf
firmware: export FW_REAL_BENCH_IMAGE := $(FW_B)/nspp_fw_bench_real.elf
firmware: export FW_REAL_IMAGE_NOLTO := $(FW_B)/nspp_fw_real_nolto.elf
firmware: export FW_REAL_SIZES := $(FW_B)/sizes-default.o $(FW_B)/sizes-fw_real.o
firmware: export FW_REAL_CFGLIB := $(BUILD)/fwcfg_real/libnspp.a

# ---------------------------------------------------------------- unit tests
# The core unit tests are the host's own sources (tests/test_<module>.c): tests/check.h
# maps their cmocka assertions onto the harness (fw_test.h) under NSPP_CHECK_TARGET. One
# image per test program, linked with the same archive `make firmware` reports (config.h
# defaults). Test-style warnings as on the host; -Wno-format because int32_t is long
# here (the same width as the int the host's printf formats expect), -Wno-unused-* for
# the helpers of the few host-only tests. printf reaches the semihosted output
# (fw_test.c's _write), floats included (-u _printf_float).
FWT_MODULES := types geom grid voronoi planner control avoid agent msg
FWT_CFLAGS := $(FW_ARCH) -Os -g -ffunction-sections -fdata-sections -fno-math-errno $(FW_SIZE_FLAGS) \
              -std=c11 -Wall -Wextra -Wshadow -Werror -Wno-unused-parameter -Wno-format \
              -Wno-unused-function -Wno-unused-const-variable \
              -Iinclude -I$(FW_DIR) -I$(GEN) -Itests -Itools -DNSPP_CHECK_TARGET -MMD -MP
FWT_LDFLAGS := $(FW_LDFLAGS) -u _printf_float
FWT_ELF  := $(FWT_MODULES:%=$(FW_B)/tests/test_%.elf)
$(FW_B)/tests/test_planner.o $(FW_B)/tests/test_planner_fwcfg.o: $(PM_HEADERS)

$(FW_B)/tests/test_%.o: tests/test_%.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(FWT_CFLAGS) -c $< -o $@
$(FW_B)/tests/test_%.elf: $(FW_B)/tests/test_%.o $(FW_HARNESS) $(BUILD)/fw/libnspp.a $(FW_DIR)/mps2_an386.ld
	$(CROSS)gcc $(FWT_LDFLAGS) -Wl,-Map=$@.map -o $@ $< $(FW_HARNESS) $(BUILD)/fw/libnspp.a $(FW_LDLIBS)
# Some run again at the firmware's own capacities (nspp_fw_config.h), linked with the
# archive the shipped image uses: test_voronoi (NSPP_VORONOI_WIDE 0, so the span limit
# is 1023 px; NSPP_VORONOI_CELLS 0), test_grid (NSPP_GRID_WIDE 0: no int64 walk, grids
# wider or taller than NSPP_GRID_SPAN_LIMIT px are NSPP_ERR_RANGE; NSPP_GRID_LAYERS 1),
# test_planner (attach finds the start's and goal's cells by scanning the edges). The
# %_fwcfg rules win over the plain ones above by their shorter stem.
FWT_FWCFG := grid voronoi planner
FWT_ELF += $(FWT_FWCFG:%=$(FW_B)/tests/test_%_fwcfg.elf)
# The real-floor image's configuration (nspp_fw_real_config.h: the firmware capacities,
# every real-floor switch on), linked with its archive: the agent, the control law and the
# sector and the live-lock detector, the modules whose code those switches add
# (test_agent's fault-model and moving-priority tests, test_control's steering,
# test_avoid's speed scaling, test_livelock). About 20 s
# of QEMU time on an idle core, test_agent most of it.
FWT_FWREAL := agent control avoid livelock
FWT_ELF += $(FWT_FWREAL:%=$(FW_B)/tests/test_%_fwcfg_real.elf)
.SECONDARY: $(FWT_ELF) $(FWT_ELF:.elf=.o)

firmware-test:: $(FWT_ELF)
	@QEMU="$(FW_QEMU) $(FW_QEMU_ARGS)" TIMEOUT=$(FW_TIMEOUT) JOBS=$(FW_TEST_JOBS) BUILD=$(BUILD) \
	  $(FW_DIR)/run_fw_tests.sh $(FWT_ELF)

-include $(shell find $(FW_B) $(BUILD)/fwcfg $(BUILD)/fwlto $(FW_CONFIGS:%=$(BUILD)/fwcfg%) $(FW_CONFIGS:%=$(BUILD)/fwlto%) -name '*.d' 2>/dev/null)
