#!/usr/bin/env bash
# Firmware report for the Cortex-M4F build:
#   firmware/fw_report.sh build/fw/libnspp.a "forbidden symbols..."
# 1. The archive (config.h defaults): .text/.data/.bss per object and in total, external
#    symbols, the largest -fstack-usage frames; fails on a heap or stdio symbol.
# 2. Soft-double helpers and double libm calls: an explicit allow-list with reasons
#    (firmware/soft_double.txt); fails on one that is not listed.
# 3. When FW_IMAGE is set (make firmware sets it, see firmware/fw.mk): the shipped
#    image's budget table (flash, RAM, stack) with PASS/OVER markers (FW_IMAGE: the
#    shipped image, app.c, LTO; FW_IMAGE_NOLTO: the same without LTO, for the flash split
#    by origin; FW_BENCH_IMAGE: the bench image, main.c, for the painted and disassembled
#    stack per entry point), the workspace of each
#    module at both configurations (FW_SIZES), the worst-case stack of each public entry
#    point from the call graph (-fcallgraph-info=su), and the stack measured by painting
#    in QEMU when qemu-system-arm is installed.
# 4. When FW_REAL_IMAGE is set: part 3 again for the real-floor image (FW_REAL_IMAGE,
#    FW_REAL_BENCH_IMAGE, FW_REAL_IMAGE_NOLTO, FW_REAL_SIZES, FW_REAL_CFGLIB) against its
#    own flash budget (FW_REAL_BUDGET_TEXT, 64 KiB), RAM and stack as in part 3.
# Budgets are reported, not enforced, unless FW_STRICT=1 (then OVER fails).
set -u
lib=$1; forbidden=($2); fw_args=("$@")
CROSS=${CROSS:-arm-none-eabi-}
here=$(cd "$(dirname "$0")" && pwd)
BUDGET_TEXT=${BUDGET_TEXT:-32768}
BUDGET_RAM=${BUDGET_RAM:-65536}
BUDGET_STACK=${BUDGET_STACK:-4096}
status=0

# The .su/.ci files of the archive's members only (a build tree may keep those of a
# source file that has since gone).
of_members() { # archive, suffix: the files beside the archive's objects
    find "$(dirname "$1")" -name "*$2" 2>/dev/null | sort | \
        awk -v m="$(${CROSS}ar t "$1" | tr '\n' ' ')" -v sfx="$2" \
            'BEGIN { n = split(m, a, " "); for (i = 1; i <= n; i++) keep[a[i]] = 1 }
             { b = $0; sub(/.*\//, "", b); sub(sfx "$", ".o", b); if (b in keep) print }'
}
# Helpers of the ARM run-time ABI that take or return double, and libm's double calls.
# __aeabi_f2lz/__aeabi_f2ulz (float -> 64-bit integer) are listed too: libgcc implements
# them (__fixsfdi, __fixunssfdi) with soft-double multiply and subtract.
DBL_RE='^__aeabi_(d[a-z]+|cd[a-z]+|u?[fil]2d|d2[a-z]+|u?l2d|f2u?lz)$|^__(adddf3|subdf3|muldf3|divdf3|extendsfdf2|truncdfsf2|floatsidf|fixdfsi|fixu?nssfdi|fixsfdi)$'
# FW_IMAGE_ONLY=1: the image part only (the second image's run, see the end).
if [ "${FW_IMAGE_ONLY:-0}" != 1 ]; then
echo "firmware: $lib (Cortex-M4F, -Os, hard float, config.h defaults)"
${CROSS}size -t "$lib" | awk 'NR==1{printf "  %-22s %8s %6s %6s\n","object","text","data","bss"; next}
  {name=$6; if (name=="(TOTALS)") name="total"; printf "  %-22s %8d %6d %6d\n", name, $1, $2, $3}'
# Symbols the archive needs from outside itself (references between its own objects removed).
defd=$(${CROSS}nm -g --defined-only "$lib" 2>/dev/null | awk 'NF==3{print $3}' | sort -u)
undef=$(${CROSS}nm -u "$lib" 2>/dev/null | awk 'NF==2 && $1=="U"{print $2}' | sort -u | comm -23 - <(echo "$defd"))
bad=()
for s in "${forbidden[@]}"; do
    if grep -qx "$s" <<<"$undef"; then bad+=("$s"); fi
done
# Any other stdio/heap entry point (e.g. __printf_chk, _malloc_r, iprintf).
while read -r s; do
    [ -n "$s" ] && bad+=("$s")
done < <(grep -E '(^_?_?(i|s|sn|v|f)?printf|_malloc_r$|_free_r$|^_?_?(std(in|out|err))|^_impure_ptr$|^(f|)puts$|^fopen$|^fwrite$)' <<<"$undef" | grep -vxF -f <(printf '%s\n' "${forbidden[@]}"))
echo "  external symbols: $(tr '\n' ' ' <<<"$undef")"
su=$(of_members "$lib" .su)
if [ -n "$su" ]; then
    echo "  largest stack frames (-fstack-usage, bytes):"
    cat $su | sort -t$'\t' -k2 -n -r | head -5 | awk -F'\t' '{printf "    %6d  %s (%s)\n", $2, $1, $3}'
fi

# ---------------------------------------------------------------- soft double
LIBM_DBL='sin cos tan asin acos atan atan2 sinh cosh tanh exp exp2 log log2 log10 pow sqrt cbrt hypot fabs floor ceil round lround trunc fmod fmin fmax copysign'
dbl=$(grep -E "$DBL_RE" <<<"$undef"; for f in $LIBM_DBL; do grep -x "$f" <<<"$undef"; done)
allow=$(grep -v '^[[:space:]]*#' "$here/soft_double.txt" 2>/dev/null | awk 'NF{print $1}')
echo "  soft-double helpers and double libm calls referenced by the archive:"
if [ -z "$dbl" ]; then
    echo "    none (allowed list: firmware/soft_double.txt, $(wc -w <<<"$allow") entries)"
else
    for s in $dbl; do
        users=$(${CROSS}nm -A "$lib" 2>/dev/null | awk -v s="$s" '$NF==s && $(NF-1)=="U"{split($1,a,":"); print a[2]}' | sort -u | tr '\n' ' ')
        if grep -qx "$s" <<<"$allow"; then
            why=$(grep -v '^[[:space:]]*#' "$here/soft_double.txt" | awk -v s="$s" '$1==s{$1=""; sub(/^ /,""); print; exit}')
            printf '    %-18s allowed: %s (in %s)\n' "$s" "$why" "$users"
        else
            printf '    %-18s NEW, not in firmware/soft_double.txt (in %s)\n' "$s" "$users"
            status=1
        fi
    done
fi
if [ ${#bad[@]} -gt 0 ]; then
    echo "firmware: FAIL: the archive references forbidden symbols: ${bad[*]}" >&2
    exit 1
fi
[ $status -eq 0 ] || echo "firmware: FAIL: a soft-double helper that is not on the allowed list (see above)" >&2
echo "firmware: archive OK (no heap or stdio symbol)"

fi

[ -n "${FW_IMAGE:-}" ] && [ -f "$FW_IMAGE" ] || exit $status

# ---------------------------------------------------------------- image budget
mark() { # used limit
    if [ "$1" -le "$2" ]; then echo PASS; else echo "OVER by $(( $1 - $2 ))"; fi
}
over=0
sec() { ${CROSS}size -A "$FW_IMAGE" | awk -v n="$1" '$1==n{print $2; f=1} END{if(!f) print 0}'; }
text=$(sec .text); exidx=$(sec .ARM.exidx); init=$(sec .init_array)
data=$(sec .data); bss=$(sec .bss); stk_res=$(sec .stack)
flash=$((text + exidx + init + data))
cfglib=${FW_CFGLIB:-}
# Flash by origin, from the linker map's input sections (after "Linker script and memory
# map": the discarded ones are listed before it): the library, the C run-time (libm,
# libc, libgcc) and the image's own code (startup, semihosting output, the scenario).
flash_lib=0; flash_rt=0; flash_own=0
split_img=${FW_IMAGE_NOLTO:-$FW_IMAGE}
bench_img=${FW_BENCH_IMAGE:-$FW_IMAGE}
if [ -f "$split_img.map" ]; then
    read -r flash_lib flash_rt flash_own < <(awk '
        function hex(h,   i, c, v) { v = 0; h = tolower(h); sub(/^0x/, "", h)
            for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + c }
            return v }
        function add(sz, file) {
            if (file ~ /libnspp\.a/) lib += sz
            else if (file ~ /lib(m|c|c_nano|g|g_nano|gcc|nosys|rdimon)\.a/) rt += sz
            else own += sz }
        /^Linker script and memory map/ { on = 1; next }
        !on { next }
        /^ \.(text|rodata|ARM\.exidx|vectors)/ {
            if (NF >= 4 && $2 ~ /^0x/) add(hex($3), $4)
            else if (NF == 1) pend = 1
            next }
        pend && NF >= 3 && $1 ~ /^0x/ { add(hex($2), $3) }
        { pend = 0 }
        END { print lib + 0, rt + 0, own + 0 }' "$split_img.map")
fi

# Measured in QEMU: the image prints "fw-stack <entry> <bytes>" lines (painted stack).
meas=""
QEMU_BIN=${FW_QEMU:-qemu-system-arm}
if command -v "$QEMU_BIN" >/dev/null 2>&1; then
    for img in "$FW_IMAGE" "$bench_img"; do
        out=$(timeout 20 "$QEMU_BIN" -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
              -semihosting-config enable=on,target=native -kernel "$img" 2>&1)
        rc=$?
        if [ $rc -ne 0 ]; then
            echo "firmware: FAIL: $img exited with status $rc in QEMU:" >&2
            tail -5 <<<"$out" | sed 's/^/    /' >&2
            status=1
        fi
        if [ "$img" = "$FW_IMAGE" ]; then ship_out=$out; fi
        meas=$out   # the bench image's output (the last one run) has the fw-stack lines
    done
fi

# Soft-double code linked into the image, and the reference that pulled each member in
# (the linker map's "archive member included to satisfy reference by file (symbol)").
# Also the 64-bit integer -> float helpers (__aeabi_l2f/ul2f: __floatdisf and the soft-float
# adder behind it, 540 bytes): the archive at config.h defaults may reference them (wide
# Voronoi build), the firmware configuration converts through fl32/fl64 and links none.
IMG_RE="$DBL_RE|^__aeabi_u?l2f\$|^__floatu?n?disf\$"
img_dbl=""
if [ -f "$FW_IMAGE.map" ]; then
    img_dbl=$(awk -v re="$IMG_RE" '
        /^Discarded input sections/ { exit }
        /^[^ ].*\.a\(.*\.o\)$/ { member = $0; sub(/.*\//, "", member); next }
        member != "" && /^ +[^ ].*\(.*\)$/ {
            sym = $NF; gsub(/[()]/, "", sym); by = $1; sub(/.*\//, "", by)
            if (sym ~ re) printf "%s <- %s (%s)\n", member, by, sym
            member = ""
        }' "$FW_IMAGE.map")
fi

# Worst-case stack of each public entry point (fw configuration), from the call graph.
ci=$(of_members "$cfglib" .ci)
entries=$(${CROSS}nm -g --defined-only "$cfglib" | awk '$2=="T"{print $3}' | sort | tr '\n' ' ')
sg=$(awk -f "$here/stack_graph.awk" -v entries="$entries" -v indirect="$here/stack_indirect.txt" $ci)
# The same from the linked image's disassembly (covers libm/libc/libgcc code too).
sb=$(${CROSS}objdump -d --no-show-raw-insn "$bench_img" | \
     awk -f "$here/stack_bin.awk" -v entries="$entries" -v indirect="$here/stack_indirect.txt")
stack_static=$(cat <(echo "$sg") <(echo "$sb") | awk '$2 ~ /^[0-9]+$/ && $2>m {m=$2} END{print m+0}')
stack_meas=$(awk '$1=="fw-stack" && $3>m {m=$3} END{print m+0}' <<<"$meas")
stack_worst=$(( stack_static > stack_meas ? stack_static : stack_meas ))
ram=$((data + bss + stack_worst))

echo
echo "firmware image: $FW_IMAGE (${FW_WHAT:-the shipped image, the paper budget}: startup, libnspp, the scenario, a one-line result;"
echo "  QEMU mps2-an386, ${FW_CONFIG_NAME:-capacities firmware/nspp_fw_config.h}; the bench code is in $bench_img)"
echo "  sections: .text+.rodata $text, .ARM.exidx $exidx, .data $data, .bss $bss (bytes);"
echo "            flash by origin (from $split_img, same image without LTO: $(( flash_lib + flash_rt + flash_own )) bytes):"
echo "              libnspp $flash_lib, C run-time (libm/libc/libgcc) $flash_rt, image's own code (startup, scenario, report) $flash_own"
echo "            stack reserved in the emulator: $stk_res (not budgeted; .fwbench profile buffers excluded too)"
printf '  %-36s %9s %9s  %s\n' "budget" "used" "limit" "verdict"
m=$(mark $flash $BUDGET_TEXT); [ "${m%% *}" = PASS ] || over=1
printf '  %-36s %9d %9d  %s\n' "flash: .text+.rodata+.data image" $flash $BUDGET_TEXT "$m"
m=$(mark $ram $BUDGET_RAM); [ "${m%% *}" = PASS ] || over=1
printf '  %-36s %9d %9d  %s\n' "RAM: .data+.bss+worst stack" $ram $BUDGET_RAM "$m"
m=$(mark $stack_worst $BUDGET_STACK); [ "${m%% *}" = PASS ] || over=1
printf '  %-36s %9d %9d  %s\n' "stack: worst entry point" $stack_worst $BUDGET_STACK "$m"
echo "    (worst of: static bound $stack_static (source call graph or image disassembly), painted in QEMU $stack_meas)"

# Workspaces at both configurations (arrays of sizeof(type) bytes in sizes.c).
if [ -n "${FW_SIZES:-}" ]; then
    set -- $FW_SIZES
    echo "  workspace sizes, bytes (sizeof at config.h defaults | at ${FW_CONFIG_HDR:-nspp_fw_config.h}):"
    join -a1 -a2 -e '-' -o '0,1.2,2.2' \
        <(${CROSS}nm -S "$1" | awk '$4 ~ /^fwsize__/ {sub(/^fwsize__/,"",$4); print $4, strtonum_($2)} function strtonum_(h,i,c,v){v=0;h=tolower(h);for(i=1;i<=length(h);i++){c=index("0123456789abcdef",substr(h,i,1))-1;v=v*16+c}return v}' | sort) \
        <(${CROSS}nm -S "$2" | awk '$4 ~ /^fwsize__/ {sub(/^fwsize__/,"",$4); print $4, strtonum_($2)} function strtonum_(h,i,c,v){v=0;h=tolower(h);for(i=1;i<=length(h);i++){c=index("0123456789abcdef",substr(h,i,1))-1;v=v*16+c}return v}' | sort) |
    awk '{ kind = ($1 ~ /^NSPP_/) ? "capacity" : "sizeof"; printf "    %-8s %-22s %9s %9s\n", kind, $1, $2, $3 }'
fi

echo "  worst-case stack per public entry point, bytes, at ${FW_CONFIG_HDR:-nspp_fw_config.h}:"
echo "    graph: -fcallgraph-info=su of the archive (calls into libm/libc, flagged ext:, not counted)"
echo "    image: disassembly of the linked image, libm/libc included (- : not linked into the image)"
echo "    painted: measured in QEMU on the image's scenario (- : not called by it)"
printf '    %-34s %6s %6s %8s  %-5s %s\n' "entry point" "graph" "image" "painted" "" "flags, deepest path (image if linked, else graph)"
while read -r name bytes flags path; do
    [ -n "$name" ] || continue
    p=$(awk -v n="$name" '$1=="fw-stack" && $2==n {print $3}' <<<"$meas")
    read -r _ bb bflags bpath < <(awk -v n="$name" '$1==n' <<<"$sb")
    [ "${bb:-?}" = "?" ] && { bb="-"; bflags=""; bpath=""; }
    w=$bytes; [ "$w" = "?" ] && w=0
    [ "$bb" != "-" ] && [ "$bb" -gt "$w" ] && w=$bb
    [ -n "$p" ] && [ "$p" -gt "$w" ] && w=$p
    v=$([ "$w" -le "$BUDGET_STACK" ] && echo PASS || echo OVER)
    if [ "$bb" != "-" ]; then
        f=$bflags; [ "$f" = "-" ] && f=""; path=$bpath
    else
        f=$flags; [ "$f" = "-" ] && f=""
    fi
    printf '    %-34s %6s %6s %8s  %-5s %s\n' "$name" "$bytes" "$bb" "${p:--}" "$v" "${f:+[$f] }$path"
done <<<"$sg"

echo "  soft-double and int64 -> float code linked into the image (member <- the reference that pulled it in):"
if [ -z "$img_dbl" ]; then
    echo "    none"
else
    sed 's/^/    /' <<<"$img_dbl"
    echo "firmware: FAIL: soft-double or int64 -> float helper code in the image (see above)" >&2
    status=1
fi
if [ -n "$meas" ]; then
    echo "  shipped image output in QEMU: ${ship_out:-}"
    echo "  bench image output in QEMU (no -icount: instruction counts come from make bench):"
    grep -v '^fw-stack ' <<<"$meas" | sed 's/^/    /'
fi
budget_name=${FW_BUDGET_NAME:-budget}
if [ $over -ne 0 ]; then
    echo "firmware: $budget_name: OVER (see above)"
    [ "${FW_STRICT:-0}" = 1 ] && status=1
else
    echo "firmware: $budget_name: PASS (flash <= $BUDGET_TEXT, RAM <= $BUDGET_RAM, stack <= $BUDGET_STACK bytes)"
fi
# The real-floor image (FW_REAL_*: make firmware sets them): the same image part against
# its own flash budget (FW_REAL_BUDGET_TEXT, default 64 KiB: docs/firmware.md#real-floor-image).
if [ "${FW_IMAGE_ONLY:-0}" != 1 ] && [ -n "${FW_REAL_IMAGE:-}" ]; then
    echo
    FW_IMAGE_ONLY=1 FW_IMAGE=$FW_REAL_IMAGE FW_BENCH_IMAGE=${FW_REAL_BENCH_IMAGE:-$FW_REAL_IMAGE} \
    FW_IMAGE_NOLTO=${FW_REAL_IMAGE_NOLTO:-} FW_SIZES=${FW_REAL_SIZES:-} FW_CFGLIB=${FW_REAL_CFGLIB:-} \
    BUDGET_TEXT=${FW_REAL_BUDGET_TEXT:-65536} FW_BUDGET_NAME="real-floor budget" \
    FW_WHAT="the real-floor image, a 64 KiB-flash part" FW_CONFIG_HDR=nspp_fw_real_config.h \
    FW_CONFIG_NAME="capacities firmware/nspp_fw_config.h, every real-floor switch on (firmware/nspp_fw_real_config.h)" \
        "$0" "${fw_args[@]}" || status=1
fi
# The warehouse-floor image (FW_FLOOR_*: firmware/floor.mk): its own report.
if [ "${FW_IMAGE_ONLY:-0}" != 1 ] && [ -n "${FW_FLOOR_IMAGE:-}" ]; then
    "$here/fw_floor_report.sh" || status=1
fi
exit $status
