#!/usr/bin/env bash
# Firmware report for the Cortex-M4F archive:
#   bench/fw_report.sh build/fw/libnspp.a "forbidden symbols..."
# Prints .text/.data/.bss per object and in total, the soft-double helpers it pulls in,
# the worst -fstack-usage frame per file, and fails when the archive references a
# heap or stdio symbol.
set -u
lib=$1; forbidden=($2)
CROSS=${CROSS:-arm-none-eabi-}
echo "firmware: $lib (Cortex-M4F, -Os, hard float)"
${CROSS}size -t "$lib" | awk 'NR==1{printf "  %-22s %8s %6s %6s\n","object","text","data","bss"; next}
  {name=$6; if (name=="(TOTALS)") name="total"; printf "  %-22s %8d %6d %6d\n", name, $1, $2, $3}'
undef=$(${CROSS}nm -u "$lib" 2>/dev/null | awk 'NF==2 && $1=="U"{print $2}' | sort -u)
bad=()
for s in "${forbidden[@]}"; do
    if grep -qx "$s" <<<"$undef"; then bad+=("$s"); fi
done
# Any other stdio/heap entry point (e.g. __printf_chk, _malloc_r, iprintf).
while read -r s; do
    [ -n "$s" ] && bad+=("$s")
done < <(grep -E '(^_?_?(i|s|sn|v|f)?printf|_malloc_r$|_free_r$|^_?_?(std(in|out|err))|^_impure_ptr$|^(f|)puts$|^fopen$|^fwrite$)' <<<"$undef" | grep -vxF -f <(printf '%s\n' "${forbidden[@]}"))
dbl=$(grep -E '^__aeabi_(d|[fil]2d|d2)|^__aeabi_.*d$' <<<"$undef" | tr '\n' ' ')
echo "  soft-double helpers: ${dbl:-none}"
echo "  external symbols: $(tr '\n' ' ' <<<"$undef")"
su=$(find "$(dirname "$lib")" -name '*.su' 2>/dev/null)
if [ -n "$su" ]; then
    echo "  largest stack frames (-fstack-usage, bytes):"
    cat $su | sort -t$'\t' -k2 -n -r | head -5 | awk -F'\t' '{printf "    %6d  %s (%s)\n", $2, $1, $3}'
fi
if [ ${#bad[@]} -gt 0 ]; then
    echo "firmware: FAIL: the archive references forbidden symbols: ${bad[*]}" >&2
    exit 1
fi
echo "firmware: OK (no heap or stdio symbol)"
