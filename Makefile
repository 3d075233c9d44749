# NSPP — library, testbed, tests, firmware checks and benchmarks.
# `make help` lists the targets. Everything is built under build/.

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

# ---------------------------------------------------------------- flags
WARN     := -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Werror
TWARN    := -std=c11 -Wall -Wextra -Wshadow -Werror -Wno-unused-parameter
CPPFLAGS := -Iinclude -MMD -MP
HOST_OPT := -O2 -g
SAN      := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
FW_ARCH  := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
FW_FLAGS := $(FW_ARCH) -Os -ffunction-sections -fdata-sections -fno-math-errno \
            -Wdouble-promotion -Wfloat-conversion -fstack-usage $(WARN)

CJSON_CFLAGS := -I/usr/include/cjson
TB_LIBS  := -lbox2d -lcjson -lOSMesa -lpng -lstdc++ -lm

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
# host: optimised library and testbed   test: library with NSPP_UNIT_TESTING
# asan: the same under ASan+UBSan        fw:   Cortex-M4F cross build
HOST_OBJ := $(LIB_SRC:%.c=$(BUILD)/host/%.o)
TEST_OBJ := $(LIB_SRC:%.c=$(BUILD)/test/%.o)
ASAN_OBJ := $(LIB_SRC:%.c=$(BUILD)/asan/%.o)
FW_OBJ   := $(LIB_SRC:%.c=$(BUILD)/fw/%.o)
TBH_OBJ  := $(TB_LIBSRC:%.c=$(BUILD)/host/%.o) $(TB_CXX:%.cpp=$(BUILD)/host/%.o)
TBT_OBJ  := $(TB_LIBSRC:%.c=$(BUILD)/test/%.o) $(TB_CXX:%.cpp=$(BUILD)/test/%.o)
TBA_OBJ  := $(TB_LIBSRC:%.c=$(BUILD)/asan/%.o) $(TB_CXX:%.cpp=$(BUILD)/asan/%.o)

$(BUILD)/host/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(WARN) $(HOST_OPT) -c $< -o $@
$(BUILD)/test/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DNSPP_UNIT_TESTING $(WARN) $(HOST_OPT) -c $< -o $@
$(BUILD)/asan/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DNSPP_UNIT_TESTING $(WARN) $(SAN) -c $< -o $@
$(BUILD)/fw/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(CROSS)gcc $(CPPFLAGS) $(FW_FLAGS) -c $< -o $@

# testbed (C11 + one C++ file behind a C header)
TB_CFLAGS := $(CPPFLAGS) -Itestbed $(CJSON_CFLAGS) $(TWARN) -D_POSIX_C_SOURCE=200809L
TB_CXXFLAGS := $(CPPFLAGS) -Itestbed -std=c++14 -Wall -Wextra -Werror
$(BUILD)/host/testbed/%.o: testbed/%.c
	@mkdir -p $(@D)
	$(CC) $(TB_CFLAGS) $(HOST_OPT) -c $< -o $@
$(BUILD)/host/testbed/%.o: testbed/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(TB_CXXFLAGS) $(HOST_OPT) -c $< -o $@
$(BUILD)/test/testbed/%.o: testbed/%.c
	@mkdir -p $(@D)
	$(CC) $(TB_CFLAGS) $(HOST_OPT) -c $< -o $@
$(BUILD)/test/testbed/%.o: testbed/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(TB_CXXFLAGS) $(HOST_OPT) -c $< -o $@
$(BUILD)/asan/testbed/%.o: testbed/%.c
	@mkdir -p $(@D)
	$(CC) $(TB_CFLAGS) $(SAN) -c $< -o $@
$(BUILD)/asan/testbed/%.o: testbed/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(TB_CXXFLAGS) $(SAN) -c $< -o $@

# ---------------------------------------------------------------- library
$(BUILD)/host/libnspp.a: $(HOST_OBJ)
	@rm -f $@; $(AR) rcs $@ $^
$(BUILD)/test/libnspp.a: $(TEST_OBJ)
	@rm -f $@; $(AR) rcs $@ $^
$(BUILD)/asan/libnspp.a: $(ASAN_OBJ)
	@rm -f $@; $(AR) rcs $@ $^
$(BUILD)/fw/libnspp.a: $(FW_OBJ)
	@rm -f $@; $(CROSS)ar rcs $@ $^

.PHONY: all lib testbed test unit unit-opt unit-asan firmware firmware-test bench fuzz run \
        install clean help deps deps-bench deps-fuzz
all: lib testbed
lib: $(BUILD)/host/libnspp.a

# ---------------------------------------------------------------- testbed
$(BUILD)/testbed: $(BUILD)/host/testbed/main.o $(TBH_OBJ) $(BUILD)/host/libnspp.a
	$(CXX) -o $@ $^ $(TB_LIBS)
testbed: $(if $(wildcard $(TB_MAIN)),$(BUILD)/testbed)

# ---------------------------------------------------------------- unit tests
UT_CFLAGS := $(CPPFLAGS) -Itestbed -Itests $(CJSON_CFLAGS) -DNSPP_UNIT_TESTING $(TWARN) -D_POSIX_C_SOURCE=200809L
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

# test_voronoi again in three more builds of the Voronoi sources (src/voronoi*.c, each
# on its own objects; docs/voronoi-internals.md): _narrow, the firmware's shipped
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
ifneq ($(wildcard tests/test_voronoi.c),)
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
endif
.SECONDARY: $(UT_OPT_BIN) $(UT_ASAN_BIN)

unit-opt: $(UT_OPT_BIN)
	@tests/run_tests.sh "optimised" $(UT_OPT_BIN)
unit-asan: $(UT_ASAN_BIN)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	  tests/run_tests.sh "asan+ubsan" $(UT_ASAN_BIN)
unit: unit-opt unit-asan

# `make test`: set-up, both unit-test builds, the firmware checks; one closing tally.
test: deps
	@rm -f $(BUILD)/results/*.tally
	@$(MAKE) --no-print-directory -j$(JOBS) $(UT_OPT_BIN) $(UT_ASAN_BIN) testbed
	@$(MAKE) --no-print-directory unit-opt
	@$(MAKE) --no-print-directory unit-asan
	@$(MAKE) --no-print-directory firmware
	@$(MAKE) --no-print-directory firmware-test
	@tests/run_tests.sh --total

# ---------------------------------------------------------------- firmware
FW_FORBIDDEN := malloc calloc realloc free printf fprintf sprintf snprintf vprintf puts putchar \
                fopen fclose fwrite fread fputs fputc exit abort _sbrk sbrk
firmware: $(BUILD)/fw/libnspp.a
	@bench/fw_report.sh $(BUILD)/fw/libnspp.a "$(FW_FORBIDDEN)"

# `make bench` is the sum of the bench:: rules of bench/fw/*.mk and bench/*.mk; double-colon
# rules run in the order they appear, so the set-up goes first.
bench:: deps deps-bench
	@true

# Cortex-M4F unit tests under QEMU (see bench/fw/).
-include $(wildcard bench/fw/*.mk)
firmware-test::
	@true

# ---------------------------------------------------------------- bench
# (the set-up rule `bench:: deps deps-bench` comes first, before the fragments)
-include $(wildcard bench/*.mk)

# ---------------------------------------------------------------- fuzz
# libFuzzer targets (clang): defined in tests/fuzz/fuzz.mk.
-include $(wildcard tests/fuzz/*.mk)
fuzz:: deps deps-fuzz
	@true

# ---------------------------------------------------------------- run
run: deps testbed
	@if [ -x $(BUILD)/testbed ]; then \
	  $(BUILD)/testbed $(SCENARIO) --frames $(BUILD)/frames --json $(BUILD)/run.json; \
	else echo "make run: the testbed is not built yet (testbed/main.c missing)"; exit 1; fi

# ---------------------------------------------------------------- install
install: lib testbed
	install -d $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include/nspp $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(BUILD)/host/libnspp.a $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/nspp/*.h $(DESTDIR)$(PREFIX)/include/nspp/
	if [ -x $(BUILD)/testbed ]; then install -m 755 $(BUILD)/testbed $(DESTDIR)$(PREFIX)/bin/testbed; fi

clean:
	rm -rf $(BUILD)

# ---------------------------------------------------------------- set-up
DEB_PKGS        := gcc g++ make libbox2d-dev libcjson-dev libosmesa6-dev libcmocka-dev libpng-dev \
                   gcc-arm-none-eabi libnewlib-arm-none-eabi
DEB_PKGS_NOREC  := qemu-system-arm
DEB_PKGS_BENCH  := valgrind time
DEB_PKGS_FUZZ   := clang
deps:
	@tests/deps.sh "$(DEB_PKGS)" "$(DEB_PKGS_NOREC)"
deps-bench:
	@tests/deps.sh "$(DEB_PKGS_BENCH)" ""
deps-fuzz:
	@tests/deps.sh "$(DEB_PKGS_FUZZ)" ""

help:
	@echo "make            build the library and the testbed (same as 'make all')"
	@echo "make run        set up, build, run $(SCENARIO) headless (summary + frames in $(BUILD)/frames)"
	@echo "make test       set up, unit tests (optimised and ASan+UBSan), firmware build + QEMU tests"
	@echo "make lib        host static library $(BUILD)/host/libnspp.a"
	@echo "make testbed    the Box2D scenario runner $(BUILD)/testbed"
	@echo "make firmware   Cortex-M4F cross build: size table, forbidden-symbol check"
	@echo "make firmware-test  core unit tests on an emulated Cortex-M4F (qemu mps2-an386)"
	@echo "make bench      benchmarks: Voronoi scaling, replans, fleet tick, sweeps, instruction counts"
	@echo "make fuzz       libFuzzer runs (clang) of the scenario loader, Voronoi, geometry and planner (FUZZ_SECONDS each)"
	@echo "make deps       install missing Debian packages (as root) or print the apt-get line"
	@echo "make install    install library, headers and testbed under PREFIX=$(PREFIX)"
	@echo "make clean      remove $(BUILD)/"

-include $(wildcard $(BUILD)/*/*.d $(BUILD)/*/*/*.d $(BUILD)/*/*/*/*.d)
