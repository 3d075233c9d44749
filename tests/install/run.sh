#!/usr/bin/env bash
# make test-install: install libnspp and nspp-cortex-m4f into a temporary prefix, build
# the README's library example against them three ways (cc + pkg-config, a CMake project
# with find_package(nspp), the ARM cross build with pkg-config nspp-cortex-m4f), run the
# host ones, build callers with another capacity and check each fails the documented way
# (docs/integrating.md#what-happens-on-a-mismatch), then uninstall and check nothing is
# left. Prints cmocka-style "[  PASSED  ] N test(s)." lines for tests/run_tests.sh.
# Environment: MAKE, BUILD, CC, CROSS (the Makefile passes them).
set -u
MAKE=${MAKE:-make}; BUILD=${BUILD:-build}; CC=${CC:-cc}; CROSS=${CROSS:-arm-none-eabi-}
src=$(pwd)
mkdir -p "$BUILD"
T=$(mktemp -d "$(cd "$BUILD" && pwd)/install-test.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=$T/prefix                    # the install prefix (created by make install)
passed=0; failed=0
ok()   { passed=$((passed + 1)); echo "[       OK ] $1"; }
fail() { failed=$((failed + 1)); echo "[  FAILED  ] $1"; [ -f "${2:-}" ] && sed 's/^/      /' "$2" | head -20; }
check() {   # DESCRIPTION LOG COMMAND...: passes when the command succeeds
    local d=$1 log=$2; shift 2
    if "$@" >"$log" 2>&1; then ok "$d"; else fail "$d" "$log"; fi
}
mk() { "$MAKE" --no-print-directory -s BUILD="$BUILD" "$@"; }

# The README's library example: its first C block that includes nspp.h and has a main.
example=$T/example.c
for doc in README.md docs/*.md; do
    [ -f "$doc" ] || continue
    awk '/^```c$/ { inb = 1; buf = ""; next }
         inb && /^```$/ { inb = 0; if (buf ~ /#include <nspp\/nspp.h>/ && buf ~ /int main/) { printf "%s", buf; exit } next }
         inb { buf = buf $0 "\n" }' "$doc" >"$example"
    [ -s "$example" ] && { echo "example: the first C block with main() of $doc"; break; }
done
[ -s "$example" ] || { echo "[  FAILED  ] 1 test(s): no C example with main() in README.md or docs/"; exit 1; }

# ---- install
check "make install PREFIX=<tmp>" "$T/install.log" mk install PREFIX="$P"
check "make install-firmware PREFIX=<tmp>" "$T/install-fw.log" mk install-firmware PREFIX="$P"
for f in lib/libnspp.a include/nspp/nspp.h include/nspp/config.h lib/pkgconfig/nspp.pc \
         lib/cmake/nspp/nsppConfig.cmake lib/cmake/nspp/nsppConfigVersion.cmake \
         lib/libnspp-cortex-m4f.a include/nspp-cortex-m4f/nspp/config.h lib/pkgconfig/nspp-cortex-m4f.pc \
         lib/cmake/nspp-cortex-m4f/nspp-cortex-m4fConfig.cmake lib/cmake/nspp-cortex-m4f/nspp-cortex-m4fConfigVersion.cmake; do
    [ -f "$P/$f" ] || { fail "installed $f"; missing=1; }
done
[ -n "${missing:-}" ] || ok "every documented file installed"
# The manifests list exactly the files under the prefix.
find "$P" -type f | sort >"$T/found"
cat "$P"/share/nspp/*.manifest | awk '$1 == "file" {print $2}' | sort >"$T/listed"
if diff "$T/listed" "$T/found" >"$T/manifest.diff"; then ok "manifests list exactly the installed files ($(wc -l <"$T/found"))"
else fail "manifests list exactly the installed files" "$T/manifest.diff"; fi
# The baked config.h carries the archive's own configuration symbol.
sym=$(nm "$P/lib/libnspp.a" 2>/dev/null | awk '$2 == "W" && $3 ~ /^nspp_config_/ {print $3; exit}')
if [ -n "$sym" ] && grep -q "$sym" "$P/include/nspp/config.h" && grep -q '^#define NSPP_MAX_SITES ' "$P/include/nspp/config.h"
then ok "installed config.h is baked with $sym"; else fail "installed config.h is baked with the archive's configuration"; fi

export PKG_CONFIG_LIBDIR=$P/lib/pkgconfig PKG_CONFIG_PATH=
if [ "$(pkg-config --modversion nspp 2>/dev/null)" = "$(pkg-config --modversion nspp-cortex-m4f 2>/dev/null)" ] &&
   pkg-config --cflags nspp | grep -q -- '-DNSPP_MAX_SITES=' && pkg-config --cflags nspp-cortex-m4f | grep -q -- '-DNSPP_MAX_SITES=224'
then ok "pkg-config finds nspp and nspp-cortex-m4f, Cflags carry the configuration's -D flags"
else fail "pkg-config finds nspp and nspp-cortex-m4f with the configuration's -D flags"; fi

# ---- the README example, three ways
WFLAGS="-std=c11 -Wall -Wextra -Werror -O2"
# shellcheck disable=SC2046
check "README example: cc \$(pkg-config --cflags --libs nspp)" "$T/pc.log" \
    $CC $WFLAGS "$example" -o "$T/example-pc" $(pkg-config --cflags --libs nspp)
check "README example (pkg-config build) runs to the end, exit 0" "$T/pc-run.log" timeout 120 "$T/example-pc"

check "README example: CMake project, find_package(nspp), nspp::nspp" "$T/cmake.log" \
    bash -c "cmake -S '$src/tests/install/cmake' -B '$T/cmake' -DCMAKE_PREFIX_PATH='$P' -DEXAMPLE_C='$example' \
             -DCMAKE_C_COMPILER='$CC' -DCMAKE_BUILD_TYPE=Release && cmake --build '$T/cmake'"
check "README example (CMake build) runs to the end, exit 0" "$T/cmake-run.log" timeout 120 "$T/cmake/example"

# shellcheck disable=SC2046
check "README example: ${CROSS}gcc \$(pkg-config --cflags --libs nspp-cortex-m4f)" "$T/arm.log" \
    ${CROSS}gcc -std=c11 -Wall -Wextra -Werror -Os "$example" -o "$T/example-arm.elf" \
        $(pkg-config --cflags --libs nspp-cortex-m4f) --specs=nano.specs --specs=nosys.specs
if ${CROSS}readelf -h "$T/example-arm.elf" 2>/dev/null | grep -q 'Machine: *ARM' &&
   ${CROSS}nm "$T/example-arm.elf" | grep -q ' nspp_fleet_step$'
then ok "ARM build is a Cortex-M image with the library linked in"; else fail "ARM build is a Cortex-M image with the library linked in"; fi

# ---- a caller with another capacity: the documented failures, never a crash
# 1. Against the installed (baked) headers: the compile stops, naming the macro.
if $CC $WFLAGS -I"$P/include" -DNSPP_MAX_SITES=256 "$example" -o "$T/bad1" -L"$P/lib" -lnspp -lm >"$T/bad1.log" 2>&1; then
    fail "-DNSPP_MAX_SITES=256 against the installed headers: compile error" "$T/bad1.log"
elif grep -q 'error: #error "NSPP_MAX_SITES: the installed nspp was built with NSPP_MAX_SITES' "$T/bad1.log" && [ ! -e "$T/bad1" ]; then
    ok "-DNSPP_MAX_SITES=256 against the installed headers: compile error naming NSPP_MAX_SITES"
else fail "-DNSPP_MAX_SITES=256 against the installed headers: compile error naming NSPP_MAX_SITES" "$T/bad1.log"; fi
$CC $WFLAGS -I"$P/include" -DNSPP_VORONOI_WIDE=0 "$example" -o "$T/bad1b" -L"$P/lib" -lnspp -lm >"$T/bad1b.log" 2>&1
if [ ! -e "$T/bad1b" ] && grep -q '#error "NSPP_VORONOI_WIDE: the installed nspp' "$T/bad1b.log"; then
    ok "-DNSPP_VORONOI_WIDE=0 against the installed headers: compile error naming NSPP_VORONOI_WIDE"
else fail "-DNSPP_VORONOI_WIDE=0 against the installed headers: compile error naming NSPP_VORONOI_WIDE" "$T/bad1b.log"; fi

# 2. Headers that do not know the installed configuration (the source tree's), other
#    capacity: the link fails, naming the caller's configuration symbol.
if $CC $WFLAGS -I"$src/include" -DNSPP_MAX_SITES=256 tests/install/mismatch.c -o "$T/bad2" -L"$P/lib" -lnspp -lm >"$T/bad2.log" 2>&1; then
    fail "source headers, -DNSPP_MAX_SITES=256, installed libnspp.a: link error" "$T/bad2.log"
elif grep -q "undefined reference to \`nspp_config_sites256_" "$T/bad2.log" && [ ! -e "$T/bad2" ]; then
    ok "source headers, -DNSPP_MAX_SITES=256, installed libnspp.a: link error naming nspp_config_sites256_..."
else fail "source headers, -DNSPP_MAX_SITES=256, installed libnspp.a: link error naming nspp_config_sites256_..." "$T/bad2.log"; fi
fwflags=$(pkg-config --cflags nspp-cortex-m4f | sed 's/-DNSPP_MAX_SITES=[0-9]*//; s/-I[^ ]*//')
# shellcheck disable=SC2086
if ${CROSS}gcc -std=c11 -Os -I"$src/include" $fwflags -DNSPP_MAX_SITES=256 tests/install/mismatch.c -o "$T/bad2.elf" \
     -L"$P/lib" -lnspp-cortex-m4f -lm --specs=nano.specs --specs=nosys.specs >"$T/bad2arm.log" 2>&1; then
    fail "ARM: source headers, -DNSPP_MAX_SITES=256, installed nspp-cortex-m4f: link error" "$T/bad2arm.log"
elif grep -q "undefined reference to \`nspp_config_sites256_vwide0_" "$T/bad2arm.log"; then
    ok "ARM: source headers, -DNSPP_MAX_SITES=256, installed nspp-cortex-m4f: link error naming nspp_config_sites256_vwide0_..."
else fail "ARM: link error naming nspp_config_sites256_vwide0_..." "$T/bad2arm.log"; fi

# 3. The link check switched off (NSPP_NO_CONFIG_SYMBOL): init returns NSPP_ERR_CONFIG.
check "control: the same caller at the library's configuration links, both inits NSPP_OK" "$T/good3.log" \
    bash -c "$CC $WFLAGS -I'$src/include' tests/install/mismatch.c -o '$T/good3' -L'$P/lib' -lnspp -lm && '$T/good3'"
if $CC $WFLAGS -I"$src/include" -DNSPP_MAX_SITES=256 -DNSPP_NO_CONFIG_SYMBOL tests/install/mismatch.c -o "$T/bad3" \
     -L"$P/lib" -lnspp -lm >"$T/bad3.log" 2>&1; then
    "$T/bad3" >"$T/bad3-run.log" 2>&1; rc=$?
    if [ "$rc" -eq 3 ] && grep -qx 'nspp_grid_init: NSPP_OK' "$T/bad3-run.log" &&
       grep -qx 'nspp_planner_init: NSPP_ERR_CONFIG' "$T/bad3-run.log"; then
        ok "-DNSPP_MAX_SITES=256 -DNSPP_NO_CONFIG_SYMBOL: links, nspp_planner_init returns NSPP_ERR_CONFIG (exit $rc)"
    else fail "-DNSPP_NO_CONFIG_SYMBOL: nspp_planner_init returns NSPP_ERR_CONFIG, no crash (exit $rc)" "$T/bad3-run.log"; fi
else fail "-DNSPP_MAX_SITES=256 -DNSPP_NO_CONFIG_SYMBOL links" "$T/bad3.log"; fi
if $CC $WFLAGS -I"$src/include" -DNSPP_GRID_MAX_CELLS=32768 -DNSPP_NO_CONFIG_SYMBOL tests/install/mismatch.c -o "$T/bad4" \
     -L"$P/lib" -lnspp -lm >"$T/bad4.log" 2>&1; then
    "$T/bad4" >"$T/bad4-run.log" 2>&1; rc=$?
    if [ "$rc" -eq 3 ] && grep -qx 'nspp_grid_init: NSPP_ERR_CONFIG' "$T/bad4-run.log"; then
        ok "-DNSPP_GRID_MAX_CELLS=32768 -DNSPP_NO_CONFIG_SYMBOL: nspp_grid_init returns NSPP_ERR_CONFIG (exit $rc)"
    else fail "-DNSPP_NO_CONFIG_SYMBOL: nspp_grid_init returns NSPP_ERR_CONFIG, no crash (exit $rc)" "$T/bad4-run.log"; fi
else fail "-DNSPP_GRID_MAX_CELLS=32768 -DNSPP_NO_CONFIG_SYMBOL links" "$T/bad4.log"; fi

# ---- DESTDIR staging, then uninstall of both
S=$T/stage
check "make install DESTDIR=<tmp> PREFIX=/opt/nspp" "$T/dest.log" mk install DESTDIR="$S" PREFIX=/opt/nspp
if [ -f "$S/opt/nspp/lib/libnspp.a" ] && grep -qx 'prefix=/opt/nspp' "$S/opt/nspp/lib/pkgconfig/nspp.pc"
then ok "DESTDIR stages under <tmp>/opt/nspp, nspp.pc says prefix=/opt/nspp"; else fail "DESTDIR staging"; fi
check "make uninstall DESTDIR=<tmp> PREFIX=/opt/nspp" "$T/dest-un.log" mk uninstall DESTDIR="$S" PREFIX=/opt/nspp
left=$(find "$S" -mindepth 1 2>/dev/null)
if [ -z "$left" ]; then ok "uninstall of the staged install leaves nothing"; else echo "$left" >"$T/left"; fail "uninstall of the staged install leaves nothing" "$T/left"; fi
check "make uninstall PREFIX=<tmp>" "$T/uninstall.log" mk uninstall PREFIX="$P"
if [ ! -e "$P" ]; then ok "uninstall removes every file and every directory install created"
else find "$P" >"$T/left"; fail "uninstall leaves nothing" "$T/left"; fi

echo "[==========] $((passed + failed)) test(s) run."
echo "[  PASSED  ] $passed test(s)."
[ "$failed" -eq 0 ] || { echo "[  FAILED  ] $failed test(s)."; exit 1; }
