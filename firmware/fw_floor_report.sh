#!/usr/bin/env bash
# Budget of the warehouse-floor image (firmware/floor.mk, docs/firmware.md#a-real-floor):
# run by firmware/fw_report.sh at the end of `make firmware` (FW_FLOOR_IMAGE set), and by
# `make firmware-floor-sweep` once per floor with FW_FLOOR_BRIEF=1 (one line each).
#   FW_FLOOR_IMAGE  the image (QEMU mps2-an386), FW_FLOOR_HOST its host check,
#   FW_FLOOR_SIZES  floor_sizes.o (sizeof per workspace), FW_FLOOR_LIB its archive,
#   FW_FLOOR_PX     the floor, FW_FLOOR_BUDGET_TEXT the flash part (1 MiB).
# Flash = .text + .rodata + .data image (the blobs and the map are .rodata); RAM = .data +
# .bss + the worst stack (static bound from the image's disassembly, or painted in QEMU,
# whichever is larger). The image's path must equal the host's (every "path" line).
set -u
CROSS=${CROSS:-arm-none-eabi-}
here=$(cd "$(dirname "$0")" && pwd)
img=$FW_FLOOR_IMAGE
BUDGET_TEXT=${FW_FLOOR_BUDGET_TEXT:-1048576}
BUDGET_RAM=${BUDGET_RAM:-65536}
BUDGET_STACK=${BUDGET_STACK:-4096}
QEMU_BIN=${FW_QEMU:-qemu-system-arm}
status=0
sec() { ${CROSS}size -A "$img" | awk -v n="$1" '$1==n{print $2; f=1} END{if(!f) print 0}'; }
text=$(sec .text); exidx=$(sec .ARM.exidx); init=$(sec .init_array); data=$(sec .data); bss=$(sec .bss)
flash=$((text + exidx + init + data))
symsz() { ${CROSS}nm -S "$2" | awk -v n="$1" '$4==n{print strtonum_($2)} function strtonum_(h,i,c,v){v=0;h=tolower(h);for(i=1;i<=length(h);i++){c=index("0123456789abcdef",substr(h,i,1))-1;v=v*16+c}return v}'; }
rblob=$(symsz fwfloor "$img"); fblob=$(symsz fwfloor_floor "$img")
out=$(timeout 60 "$QEMU_BIN" -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
      -semihosting-config enable=on,target=native -kernel "$img" 2>&1); rc=$?
host=$("$FW_FLOOR_HOST" 2>&1); hrc=$?
if [ $rc -ne 0 ] || [ $hrc -ne 0 ]; then
    echo "firmware: FAIL: warehouse-floor image (status $rc) or its host check (status $hrc):" >&2
    tail -4 <<<"$out" | sed 's/^/    /' >&2; tail -2 <<<"$host" | sed 's/^/    /' >&2
    status=1
fi
same=FAIL
if [ $status -eq 0 ] && [ -n "$(grep '^path' <<<"$out")" ] && \
   diff <(grep '^path' <<<"$out") <(grep '^path' <<<"$host") >/dev/null; then same=PASS; else status=1; fi
entries=$(${CROSS}nm -g --defined-only "$FW_FLOOR_LIB" | awk '$2=="T"{print $3}' | sort | tr '\n' ' ')
sb=$(${CROSS}objdump -d --no-show-raw-insn "$img" | \
     awk -f "$here/stack_bin.awk" -v entries="$entries" -v indirect="$here/stack_indirect.txt")
stack_static=$(awk '$2 ~ /^[0-9]+$/ && $2>m {m=$2} END{print m+0}' <<<"$sb")
stack_meas=$(awk '$1=="fw-stack" && $3>m {m=$3} END{print m+0}' <<<"$out")
stack=$(( stack_static > stack_meas ? stack_static : stack_meas ))
ram=$((data + bss + stack))
mark() { if [ "$1" -le "$2" ]; then echo PASS; else echo "OVER by $(( $1 - $2 ))"; fi; }
v_flash=$(mark $flash $BUDGET_TEXT); v_ram=$(mark $ram $BUDGET_RAM); v_stack=$(mark $stack $BUDGET_STACK)
verdict=PASS
for v in "$v_flash" "$v_ram" "$v_stack" $same; do [ "${v%% *}" = PASS ] || verdict=OVER; done
[ $same = PASS ] || verdict=FAIL
info=$(grep '^nspp-fw-floor: floor' <<<"$out" | sed 's/^nspp-fw-floor: floor //')
goal=$(symsz fwsize__nspp_roadmap_goal "$FW_FLOOR_SIZES")
if [ "${FW_FLOOR_BRIEF:-0}" = 1 ]; then
    printf '  floor %5d px: flash %7d / %d %-12s RAM %6d / %d %-12s stack %5d %-5s cost-to-go %6s B; path = host: %s\n' \
        "$FW_FLOOR_PX" $flash $BUDGET_TEXT "$v_flash" $ram $BUDGET_RAM "$v_ram" $stack "${v_stack%% *}" "$goal" $same
    [ "$same" = PASS ] || status=1
    exit $status
fi
echo
echo "firmware image: $img (the warehouse-floor image: one agent, a ${FW_FLOOR_PX} px generated floor,"
echo "  tools/gen_warehouse.sh $FW_FLOOR_PX 8 300, whose roadmap and static layer are blobs in flash; RAM sized by one"
echo "  300 px window, capacities firmware/nspp_fw_floor_config.h; a part with $BUDGET_TEXT B of flash)"
echo "  floor: ${info:-?}"
echo "  sections: .text+.rodata $text (roadmap blob $rblob, floor blob $fblob), .data $data, .bss $bss (bytes)"
printf '  %-36s %9s %9s  %s\n' "budget" "used" "limit" "verdict"
printf '  %-36s %9d %9d  %s\n' "flash: .text+.rodata+.data image" $flash $BUDGET_TEXT "$v_flash"
printf '  %-36s %9d %9d  %s\n' "RAM: .data+.bss+worst stack" $ram $BUDGET_RAM "$v_ram"
printf '  %-36s %9d %9d  %s\n' "stack: worst entry point" $stack $BUDGET_STACK "$v_stack"
echo "    (worst of: static bound $stack_static (image disassembly), painted in QEMU $stack_meas)"
echo "  workspace sizes, bytes (sizeof at nspp_fw_floor_config.h; the cost-to-go is the part that follows the floor):"
${CROSS}nm -S "$FW_FLOOR_SIZES" | awk '$4 ~ /^fwsize__/ {sub(/^fwsize__/,"",$4); printf "    %-22s %9d\n", $4, strtonum_($2)} function strtonum_(h,i,c,v){v=0;h=tolower(h);for(i=1;i<=length(h);i++){c=index("0123456789abcdef",substr(h,i,1))-1;v=v*16+c}return v}'
echo "  image output in QEMU:"
grep -v '^fw-\|^path-pt' <<<"$out" | sed 's/^/    /'
echo "  painted stack per call: $(awk '$1=="fw-stack"{printf "%s %s, ", $2, $3}' <<<"$out" | sed 's/, $//')"
echo "  the image's path ($(grep -c '^path-pt' <<<"$out") points) equals the host's plan of the same leg from the map (floor_host): $same"
echo "    host: $(grep '^floor_host' <<<"$host")"
echo "firmware: warehouse-floor budget: $verdict (flash <= $BUDGET_TEXT, RAM <= $BUDGET_RAM, stack <= $BUDGET_STACK bytes; path equal to the host's)"
[ "$verdict" = OVER ] && [ "${FW_STRICT:-0}" = 1 ] && status=1
exit $status
