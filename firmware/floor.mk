# The warehouse-floor image (docs/firmware.md#a-real-floor): a generated warehouse floor
# (tools/gen_warehouse.sh SIZE 8 300) compiled on the host into its roadmap and floor
# blobs (testbed --compile-map ... --floor ... --c-array fwfloor), linked as const arrays
# into an agent image at nspp_fw_floor_config.h (RAM sized by one 300 px window), run in
# QEMU, its path compared with the host's plan of the same leg; make firmware reports its
# budget against a part with 1 MiB of flash and 64 KiB of RAM (FW_FLOOR_BUDGET_TEXT).
#
#   FW_FLOOR_SIZE  the floor, px (default: the largest generated floor measured to fit,
#                  docs/firmware.md#a-real-floor); `make firmware FW_FLOOR_SIZE=2400`
#                  builds and reports another one
#   make firmware-floor-sweep FW_FLOOR_SWEEP="2000 2400 ..."   one budget line per floor
#
# The blobs are compiled by testbed-fwfloor: the testbed at FWFLOOR_HOST_CAPS, the whole
# floor in RAM, with the graph ids (16 bit) and roadmap buckets (16) of the image.
FW_FLOOR_SIZE ?= 2279
FW_FLOOR_SWEEP ?= 2000 2100 2200 2250 2279 2280 2300 2400 4000
FW_FLOOR_BUDGET_TEXT ?= 1048576
FWFLOOR_HOST_CAPS := -DNSPP_MAX_SITES=8192 -DNSPP_MAX_OBSTACLES=2048 -DNSPP_GRID_MAX_CELLS=6291456 \
                     -DNSPP_ROADMAP_BUCKETS=16
LIB_CC_fwfh := $(CC)
LIB_AR_fwfh := $(AR)
LIB_FLAGS_fwfh = $(FWFLOOR_HOST_CAPS) $(WARN) $(HOST_OPT)
TB_OPT_fwfh = $(FWFLOOR_HOST_CAPS) $(HOST_OPT)
$(eval $(call lib_tree,fwfh))
$(eval $(call tb_tree,fwfh))
$(BUILD)/testbed-fwfloor: $(BUILD)/fwfh/testbed/main.o $(TB_LIBSRC:%.c=$(BUILD)/fwfh/%.o) $(TB_CXX:%.cpp=$(BUILD)/fwfh/%.o) \
                          $(BUILD)/fwfh/libnspp.a
	$(CXX) -o $@ $^ $(TB_LIBS)

# FW_FLOOR_RULES S: every file of floor S (px) under $(GEN)/fwfloorS and $(BUILD)/fwfloorS.
define FW_FLOOR_RULES
FWF_G$(1) := $(GEN)/fwfloor$(1)
FWF_B$(1) := $(BUILD)/fwfloor$(1)
$$(FWF_G$(1))/floor.json: tools/gen_warehouse.sh
	@mkdir -p $$(@D)
	tools/gen_warehouse.sh $(1) 8 300 > $$@.tmp && mv $$@.tmp $$@
# Both blobs as C headers, then the capacities the image needs from them.
$$(FWF_G$(1))/compiled.stamp: $$(FWF_G$(1))/floor.json $(BUILD)/testbed-fwfloor
	$(BUILD)/testbed-fwfloor --compile-map $$< -o $$(FWF_G$(1))/fwfloor_roadmap.h --floor $$(FWF_G$(1))/fwfloor_floor.h \
	  --c-array fwfloor > $$(FWF_G$(1))/compile.txt
	@cat $$(FWF_G$(1))/compile.txt
	@sed -n 's/.*: \([0-9]*\) roadmap nodes, \([0-9]*\) links.*/#define FW_FLOOR_NODES \1\n#define FW_FLOOR_LINKS \2/p' \
	  $$(FWF_G$(1))/compile.txt > $$(FWF_G$(1))/fwfloor_caps.h
	@sed -n 's/^static const nspp_map fwfloor_map = .*, \([0-9]*\)};$$$$/#define FW_FLOOR_OBSTACLES \1/p' \
	  $$(FWF_G$(1))/fwfloor_floor.h >> $$(FWF_G$(1))/fwfloor_caps.h
	@test $$$$(wc -l < $$(FWF_G$(1))/fwfloor_caps.h) -eq 3 || { echo "firmware: $$(FWF_G$(1))/fwfloor_caps.h: counts not found"; exit 1; }
	@touch $$@
FWF_DEF$(1) := -Ifirmware -I$$(FWF_G$(1)) -DNSPP_USER_CONFIG='"nspp_fw_floor_config.h"'
$$(FWF_B$(1))/src/%.o: src/%.c $$(FWF_G$(1))/compiled.stamp firmware/nspp_fw_floor_config.h firmware/nspp_fw_real_config.h firmware/nspp_fw_config.h
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(CPPFLAGS) $$(FWF_DEF$(1)) $$(FW_FLAGS) -c $$< -o $$@
$$(FWF_B$(1))/libnspp.a: $$(LIB_SRC:%.c=$$(FWF_B$(1))/%.o)
	@rm -f $$@; $$(CROSS)ar rcs $$@ $$^
$$(FWF_B$(1))/floor_app.o: firmware/floor_app.c firmware/fw_measure.h firmware/floor_common.h $$(FWF_G$(1))/compiled.stamp firmware/nspp_fw_floor_config.h
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(FW_HCFLAGS) $$(FWF_DEF$(1)) -c $$< -o $$@
$$(FWF_B$(1))/floor_sizes.o: firmware/floor_sizes.c $$(FWF_G$(1))/compiled.stamp firmware/nspp_fw_floor_config.h
	@mkdir -p $$(@D)
	$$(CROSS)gcc $$(FW_HCFLAGS) $$(FWF_DEF$(1)) -c $$< -o $$@
$(BUILD)/fwimg/nspp_fw_floor$(1).elf: $$(FWF_B$(1))/floor_app.o $(BUILD)/fwimg/startup.o $(BUILD)/fwimg/fw_io.o $$(FWF_B$(1))/libnspp.a firmware/mps2_an386.ld
	$$(CROSS)gcc $$(FW_LDFLAGS) -Wl,-Map=$$@.map -o $$@ $$(filter %.o %.a,$$^) $$(FW_LDLIBS)
$$(FWF_B$(1))/floor_host: firmware/floor_host.c firmware/floor_common.h $$(FWF_G$(1))/compiled.stamp $(BUILD)/fwfh/libnspp.a
	@mkdir -p $$(@D)
	$$(CC) $$(CPPFLAGS) $$(FWFLOOR_HOST_CAPS) -Ifirmware -I$$(FWF_G$(1)) -std=c11 -Wall -Wextra -Werror $$(HOST_OPT) \
	  $$< -o $$@ $(BUILD)/fwfh/libnspp.a -lm
FW_FLOOR_FILES$(1) := $(BUILD)/fwimg/nspp_fw_floor$(1).elf $$(FWF_B$(1))/floor_host $$(FWF_B$(1))/floor_sizes.o $$(FWF_B$(1))/libnspp.a
endef
$(foreach s,$(sort $(FW_FLOOR_SIZE) $(FW_FLOOR_SWEEP)),$(eval $(call FW_FLOOR_RULES,$(s))))

firmware: $(FW_FLOOR_FILES$(FW_FLOOR_SIZE))
firmware: export FW_FLOOR_IMAGE := $(BUILD)/fwimg/nspp_fw_floor$(FW_FLOOR_SIZE).elf
firmware: export FW_FLOOR_HOST := $(BUILD)/fwfloor$(FW_FLOOR_SIZE)/floor_host
firmware: export FW_FLOOR_SIZES := $(BUILD)/fwfloor$(FW_FLOOR_SIZE)/floor_sizes.o
firmware: export FW_FLOOR_LIB := $(BUILD)/fwfloor$(FW_FLOOR_SIZE)/libnspp.a
firmware: export FW_FLOOR_PX := $(FW_FLOOR_SIZE)
firmware: export FW_FLOOR_BUDGET_TEXT := $(FW_FLOOR_BUDGET_TEXT)

# make bench-fw counts its replan and tick too (firmware/bench.mk).
bench-fw bench-fw-table: $(BUILD)/fwimg/nspp_fw_floor$(FW_FLOOR_SIZE).elf

.PHONY: firmware-floor-sweep
## one budget line per generated warehouse floor (FW_FLOOR_SWEEP sizes): blobs in 1 MiB of flash, the window in 64 KiB of RAM
firmware-floor-sweep: $(foreach s,$(FW_FLOOR_SWEEP),$(FW_FLOOR_FILES$(s)))
	@for s in $(FW_FLOOR_SWEEP); do \
	  FW_FLOOR_IMAGE=$(BUILD)/fwimg/nspp_fw_floor$$s.elf FW_FLOOR_HOST=$(BUILD)/fwfloor$$s/floor_host \
	  FW_FLOOR_SIZES=$(BUILD)/fwfloor$$s/floor_sizes.o FW_FLOOR_LIB=$(BUILD)/fwfloor$$s/libnspp.a FW_FLOOR_PX=$$s \
	  FW_FLOOR_BUDGET_TEXT=$(FW_FLOOR_BUDGET_TEXT) FW_FLOOR_BRIEF=1 firmware/fw_floor_report.sh || exit 1; done
