# Cortex-M4F firmware image and unit tests under QEMU (mps2-an386). Included by the
# Makefile (`-include bench/fw/*.mk`). See /work/notes/firmware.md.
#
#   make firmware        archive size table, forbidden/soft-double symbols, image budget
#                        table (text/data/bss/stack, workspaces, worst-case stack)
#   make firmware-test   the core unit tests built for Cortex-M4F, run in QEMU
#   make bench           (bench/fw/bench.mk) instructions per replan under -icount

FW_DIR    := bench/fw
FW_B      := $(BUILD)/fwimg
FW_QEMU   ?= qemu-system-arm
FW_QEMU_ARGS := -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
                -semihosting-config enable=on,target=native
FW_TIMEOUT ?= 20

# Call graphs with stack sizes (.ci beside every .o) for the worst-case stack analysis.
# An object built before this flag existed has no .ci: rebuild it (same code).
FW_FLAGS += -fcallgraph-info=su

# Code-size flags for every firmware build (archives, images, harness), measured on the
# shipped image (make firmware, LTO): none changes floating-point semantics, so the
# plans are the same bit for bit.
#   -fno-tree-loop-distribute-patterns  keeps small clear/copy loops as loops instead of
#       memset/memmove calls (memmove, 256 B of newlib, is then not linked at all)
#   -fno-schedule-insns2  no post-reload scheduling: on the in-order Cortex-M4 it only
#       hides a few load-use stalls and costs registers and code (-128 B measured)
#   -fno-ipa-modref  no mod/ref-driven specialisation across the LTO image (-100 B measured)
# Together -480 B on the shipped image (33 084 -> 32 604) and 0.2 % fewer instructions
# per replan (916 960 -> 914 800, make bench-fw). Objects do not rebuild when these
# change: use a fresh BUILD directory to compare.
# (-fno-move-loop-invariants saves 84 B more but costs 10k instructions per replan.)
# `make FW_SIZE_FLAGS= firmware` builds without them.
FW_SIZE_FLAGS ?= -fno-tree-loop-distribute-patterns -fno-schedule-insns2 -fno-ipa-modref
FW_FLAGS += $(FW_SIZE_FLAGS)

# Speed flags of single modules, measured the same way (make bench-fw, make firmware).
#   -fno-if-conversion2 on voronoi.c and grid.c: GCC's late if-conversion turns short
#       branches of the sweep and of the grid walk into IT blocks, whose skipped
#       instructions still execute (a cycle each on the M4, an instruction under QEMU's
#       -icount): -10.6 k and -2.8 k instructions per replan for +16 B (measured one
#       module at a time; on gvd, graph, shortcut, planner and fleet it costs flash for
#       under 1 k instructions); -fno-if-conversion (the early pass) with it: -1.8 k, -8 B.
#       Both now: -5.1 k for +24 B (919 880 -> 914 800, 32 580 -> 32 604 B).
#       (-O2 for the two modules: -26 k for +4.8 KiB.)
# `make FW_SPEED_FLAGS= firmware` builds without them.
FW_SPEED_FLAGS ?= -fno-if-conversion -fno-if-conversion2
FW_SPEED_MODULES := $(patsubst src/%.c,%,$(wildcard src/voronoi*.c)) grid
$(foreach d,fw fwcfg fwlto,$(foreach m,$(FW_SPEED_MODULES),$(eval $$(BUILD)/$(d)/src/$(m).o: FW_FLAGS += $$(FW_SPEED_FLAGS))))
$(foreach m,$(FW_SPEED_MODULES),$(eval $$(BUILD)/fw/src/$(m).ci: FW_FLAGS += $$(FW_SPEED_FLAGS)))
FW_CI    := $(FW_OBJ:.o=.ci)
$(BUILD)/fw/src/%.ci: src/%.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(CPPFLAGS) $(FW_FLAGS) -c $< -o $(@:.ci=.o)

# Harness and test code: same target flags, test-style warnings.
FW_HCFLAGS := $(FW_ARCH) -Os -g -ffunction-sections -fdata-sections -fno-math-errno $(FW_SIZE_FLAGS) \
              -std=c11 -Wall -Wextra -Wshadow -Wdouble-promotion -Wfloat-conversion -Werror \
              -Iinclude -I$(FW_DIR) -MMD -MP
FW_LDFLAGS := $(FW_ARCH) -nostartfiles --specs=nano.specs --specs=nosys.specs \
              -T $(FW_DIR)/mps2_an386.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments
FW_LDLIBS  := -lm -lc -lgcc
FW_HARNESS := $(FW_B)/startup.o $(FW_B)/fw_io.o $(FW_B)/fw_test.o

$(FW_B)/%.o: $(FW_DIR)/%.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) -c $< -o $@

# Library built with the firmware capacities (nspp_fw_config.h), for the image.
FWCFG_DEF := -I$(FW_DIR) -DNSPP_USER_CONFIG='"nspp_fw_config.h"'
FWCFG_OBJ := $(LIB_SRC:%.c=$(BUILD)/fwcfg/%.o)
$(BUILD)/fwcfg/src/%.o: src/%.c $(FW_DIR)/nspp_fw_config.h
	@mkdir -p $(@D)
	$(CROSS)gcc $(CPPFLAGS) $(FWCFG_DEF) $(FW_FLAGS) -c $< -o $@
$(BUILD)/fwcfg/libnspp.a: $(FWCFG_OBJ)
	@rm -f $@; $(CROSS)ar rcs $@ $^

# Which library modules exist right now (the image and the tests adapt to them).
FW_MODULES := $(patsubst src/%.c,%,$(LIB_SRC))
FW_HAVE    := $(foreach m,$(FW_MODULES),-DFW_HAVE_$(shell echo $(m) | tr a-z A-Z)=1)
# Rebuild what depends on FW_HAVE when the module list changes (a stamp with the list).
FW_STAMP   := $(FW_B)/modules.txt
$(shell mkdir -p $(FW_B) && (echo '$(FW_MODULES)' | cmp -s - $(FW_STAMP) || echo '$(FW_MODULES)' > $(FW_STAMP)))

# ---------------------------------------------------------------- images
# nspp_fw.elf: the shipped image (app.c, startup without the bench code): the flash and
# RAM budgets are measured on it. Linked with -flto against a copy of the fw-config
# archive built with -flto -ffat-lto-objects (FW_LTO=0 links the plain archive instead).
# nspp_fw_bench.elf: the bench image (main.c: instruction counter, profiler, painted
# stack per entry point); make bench-fw runs it, make firmware reads its painted stack.
FW_LTO ?= 1
FWLTO_OBJ := $(LIB_SRC:%.c=$(BUILD)/fwlto/%.o)
$(BUILD)/fwlto/src/%.o: src/%.c $(FW_DIR)/nspp_fw_config.h
	@mkdir -p $(@D)
	$(CROSS)gcc $(CPPFLAGS) $(FWCFG_DEF) $(filter-out -fcallgraph-info=su -fstack-usage,$(FW_FLAGS)) \
	  -flto -ffat-lto-objects -c $< -o $@
$(BUILD)/fwlto/libnspp.a: $(FWLTO_OBJ)
	@rm -f $@; $(CROSS)gcc-ar rcs $@ $^
FW_APP_LIB := $(if $(filter 1,$(FW_LTO)),$(BUILD)/fwlto/libnspp.a,$(BUILD)/fwcfg/libnspp.a)
FW_APP_LTO := $(if $(filter 1,$(FW_LTO)),-flto -Os $(FW_SIZE_FLAGS),)
FW_APP_OBJ := $(if $(filter 1,$(FW_LTO)),$(FW_B)/app-lto.o,$(FW_B)/app-nolto.o)

$(FW_B)/app-lto.o: $(FW_DIR)/app.c $(FW_DIR)/scenario.h $(FW_DIR)/nspp_fw_config.h
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) -flto $(FWCFG_DEF) -c $< -o $@
$(FW_B)/startup-min.o: $(FW_DIR)/startup.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) -DFW_MINIMAL -c $< -o $@
$(FW_B)/nspp_fw.elf: $(FW_APP_OBJ) $(FW_B)/startup-min.o $(FW_B)/fw_io.o $(FW_APP_LIB) $(FW_DIR)/mps2_an386.ld $(FW_B)/lto-$(FW_LTO).stamp
	$(CROSS)gcc $(FW_LDFLAGS) $(FW_APP_LTO) -Wl,-Map=$@.map -o $@ $(FW_APP_OBJ) $(FW_B)/startup-min.o \
	  $(FW_B)/fw_io.o $(FW_APP_LIB) $(FW_LDLIBS)

$(FW_B)/lto-$(FW_LTO).stamp:
	@mkdir -p $(@D); rm -f $(FW_B)/lto-*.stamp; touch $@

# The same shipped image without LTO: the flash-by-origin split comes from its map (an
# LTO map files all code under the link-time objects).
$(FW_B)/app-nolto.o: $(FW_DIR)/app.c $(FW_DIR)/scenario.h $(FW_DIR)/nspp_fw_config.h
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) $(FWCFG_DEF) -c $< -o $@
$(FW_B)/nspp_fw_nolto.elf: $(FW_B)/app-nolto.o $(FW_B)/startup-min.o $(FW_B)/fw_io.o $(BUILD)/fwcfg/libnspp.a $(FW_DIR)/mps2_an386.ld
	$(CROSS)gcc $(FW_LDFLAGS) -Wl,-Map=$@.map -o $@ $(FW_B)/app-nolto.o $(FW_B)/startup-min.o \
	  $(FW_B)/fw_io.o $(BUILD)/fwcfg/libnspp.a $(FW_LDLIBS)

$(FW_B)/main.o: $(FW_DIR)/main.c $(FW_DIR)/scenario.h $(FW_DIR)/nspp_fw_config.h $(FW_STAMP)
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) $(FWCFG_DEF) $(FW_HAVE) -c $< -o $@
$(FW_B)/nspp_fw_bench.elf: $(FW_B)/main.o $(FW_HARNESS) $(BUILD)/fwcfg/libnspp.a $(FW_DIR)/mps2_an386.ld
	$(CROSS)gcc $(FW_LDFLAGS) -Wl,-Map=$@.map -o $@ $(FW_B)/main.o $(FW_HARNESS) \
	  $(BUILD)/fwcfg/libnspp.a $(FW_LDLIBS)
# The same bench linked the way the shipped image is (LTO over the library): make
# bench-fw reports its replan too, the count of the code as shipped.
$(FW_B)/nspp_fw_bench_lto.elf: $(FW_B)/main.o $(FW_HARNESS) $(BUILD)/fwlto/libnspp.a $(FW_DIR)/mps2_an386.ld
	$(CROSS)gcc $(FW_LDFLAGS) -flto -Os $(FW_SIZE_FLAGS) -o $@ $(FW_B)/main.o $(FW_HARNESS) \
	  $(BUILD)/fwlto/libnspp.a $(FW_LDLIBS)

# Workspace sizes at both configurations, computed at build time (nm -S of arrays
# sized by sizeof: nothing has to run).
$(FW_B)/sizes-default.o: $(FW_DIR)/sizes.c $(FW_STAMP)
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) $(FW_HAVE) -c $< -o $@
$(FW_B)/sizes-fw.o: $(FW_DIR)/sizes.c $(FW_DIR)/nspp_fw_config.h $(FW_STAMP)
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) $(FWCFG_DEF) $(FW_HAVE) -c $< -o $@

firmware: $(FW_B)/nspp_fw.elf $(FW_B)/nspp_fw_nolto.elf $(FW_B)/nspp_fw_bench.elf $(FW_B)/sizes-default.o $(FW_B)/sizes-fw.o $(BUILD)/fwcfg/libnspp.a $(FW_CI)
firmware: export FW_IMAGE := $(FW_B)/nspp_fw.elf
firmware: export FW_BENCH_IMAGE := $(FW_B)/nspp_fw_bench.elf
firmware: export FW_IMAGE_NOLTO := $(FW_B)/nspp_fw_nolto.elf
firmware: export FW_SIZES := $(FW_B)/sizes-default.o $(FW_B)/sizes-fw.o
firmware: export FW_CFGLIB := $(BUILD)/fwcfg/libnspp.a

# ---------------------------------------------------------------- unit tests
# bench/fw/tests/fwt_<module>.c is built once src/<module>.c exists; it links the same
# archive `make firmware` reports (config.h defaults).
# FWT_NEEDS_<module>: further modules a test links (all must exist for it to be built).
FWT_NEEDS_control := avoid
FWT_NEEDS_planner := voronoi gvd graph shortcut grid geom
FWT_NEEDS_fleet   := planner voronoi gvd graph shortcut grid geom control avoid
comma    := ,
FWT_ALL  := $(sort $(wildcard $(FW_DIR)/tests/fwt_*.c))
fwt_mod   = $(patsubst fwt_%.c,%,$(notdir $(1)))
fwt_ready = $(if $(strip $(foreach m,$(call fwt_mod,$(1)) $(FWT_NEEDS_$(call fwt_mod,$(1))),$(if $(wildcard src/$(m).c),,missing))),,$(1))
FWT_SRC  := $(foreach t,$(FWT_ALL),$(call fwt_ready,$(t)))
FWT_SKIP := $(foreach t,$(filter-out $(FWT_SRC),$(FWT_ALL)),$(call fwt_mod,$(t)):$(subst $(eval) ,$(comma),$(strip $(foreach m,$(call fwt_mod,$(t)) $(FWT_NEEDS_$(call fwt_mod,$(t))),$(if $(wildcard src/$(m).c),,src/$(m).c)))))
FWT_ELF  := $(FWT_SRC:$(FW_DIR)/tests/%.c=$(FW_B)/tests/%.elf)

$(FW_B)/tests/%.o: $(FW_DIR)/tests/%.c $(FW_STAMP)
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) $(FW_HAVE) -c $< -o $@
$(FW_B)/tests/%.elf: $(FW_B)/tests/%.o $(FW_HARNESS) $(BUILD)/fw/libnspp.a $(FW_DIR)/mps2_an386.ld
	$(CROSS)gcc $(FW_LDFLAGS) -Wl,-Map=$@.map -o $@ $< $(FW_HARNESS) $(BUILD)/fw/libnspp.a $(FW_LDLIBS)
# Some tests run again at the firmware's own capacities (nspp_fw_config.h), linked with
# the archive the shipped image uses: fwt_voronoi (NSPP_VORONOI_WIDE 0, so the span limit
# is 1023 px; NSPP_VORONOI_CELLS 0), fwt_grid (NSPP_GRID_WIDE 0: no int64 walk, grids wider
# or taller than NSPP_GRID_SPAN_LIMIT px are NSPP_ERR_RANGE), fwt_planner (attach finds the
# start's and goal's cells by scanning the edges). The %_fwcfg rules win over the plain
# ones below by their shorter stem.
FWT_FWCFG := voronoi grid planner
FWT_ELF += $(foreach m,$(FWT_FWCFG),$(if $(filter $(FW_B)/tests/fwt_$(m).elf,$(FWT_ELF)),$(FW_B)/tests/fwt_$(m)_fwcfg.elf))
$(FW_B)/tests/%_fwcfg.o: $(FW_DIR)/tests/%.c $(FW_DIR)/nspp_fw_config.h $(FW_STAMP)
	@mkdir -p $(@D)
	$(CROSS)gcc $(FW_HCFLAGS) $(FWCFG_DEF) $(FW_HAVE) -c $< -o $@
$(FW_B)/tests/%_fwcfg.elf: $(FW_B)/tests/%_fwcfg.o $(FW_HARNESS) $(BUILD)/fwcfg/libnspp.a $(FW_DIR)/mps2_an386.ld
	$(CROSS)gcc $(FW_LDFLAGS) -Wl,-Map=$@.map -o $@ $< $(FW_HARNESS) $(BUILD)/fwcfg/libnspp.a $(FW_LDLIBS)
.SECONDARY: $(FWT_ELF) $(FWT_ELF:.elf=.o)

firmware-test:: $(FWT_ELF)
	@QEMU="$(FW_QEMU) $(FW_QEMU_ARGS)" TIMEOUT=$(FW_TIMEOUT) BUILD=$(BUILD) \
	  $(FW_DIR)/run_fw_tests.sh "$(FWT_SKIP)" $(FWT_ELF)

-include $(shell find $(FW_B) $(BUILD)/fwcfg $(BUILD)/fwlto -name '*.d' 2>/dev/null)
