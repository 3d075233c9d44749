#!/usr/bin/env bash
# Run the Cortex-M4F unit-test images under QEMU and keep a tally.
#   QEMU="qemu-system-arm -M mps2-an386 ..." TIMEOUT=20 bench/fw/run_fw_tests.sh img.elf...
# Each image prints "[fw] <suite>: N passed, N failed" and exits with the number of failed
# tests (3 after a fault). The closing line is "N passed, N failed" over all images; the
# counts also go to $BUILD/results/firmware.tally for `make test`'s grand total.
set -u
dir=${BUILD:-build}/results
mkdir -p "$dir"
passed=0; failed=0; bad=()
echo "firmware-test: Cortex-M4F unit tests on QEMU mps2-an386 (timeout ${TIMEOUT}s each)"
for elf in "$@"; do
    name=$(basename "$elf" .elf)
    log="$dir/fw-$name.log"
    start=$(date +%s%N)
    timeout "$TIMEOUT" $QEMU -kernel "$elf" >"$log" 2>&1
    rc=$?
    ms=$(( ($(date +%s%N) - start) / 1000000 ))
    line=$(grep -E '^\[fw\] .*: [0-9]+ passed, [0-9]+ failed' "$log" | tail -n1)
    p=$(sed -n 's/.*: \([0-9]*\) passed, \([0-9]*\) failed/\1/p' <<<"$line")
    f=$(sed -n 's/.*: \([0-9]*\) passed, \([0-9]*\) failed/\2/p' <<<"$line")
    p=${p:-0}; f=${f:-0}
    why=""
    if [ "$rc" -eq 124 ]; then why="timeout"; elif grep -q '^FAULT' "$log"; then why="fault"; fi
    # A crash, hang or a status that disagrees with the printed count counts as a failure.
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; [ -n "$why" ] || why="exit $rc"; fi
    if [ "$rc" -ne "$f" ] && [ -z "$why" ]; then why="exit $rc"; fi
    passed=$((passed + p)); failed=$((failed + f))
    printf '  %-10s %-24s %4d passed %3d failed  %3d.%ds %s\n' "cortex-m4f" "$name" "$p" "$f" \
        $((ms / 1000)) $(((ms % 1000) / 100)) "$why"
    if [ "$f" -ne 0 ]; then
        bad+=("$log")
        grep -E '^  FAIL|^FAULT' "$log" | head -20 | sed 's/^/      /'
    fi
done
echo "$passed $failed" > "$dir/firmware.tally"
echo "firmware-test: ${#@} images"
echo "${passed} passed, ${failed} failed"
[ "$failed" -eq 0 ] || { echo "logs: ${bad[*]}"; exit 1; }
