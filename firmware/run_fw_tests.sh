#!/usr/bin/env bash
# Run the Cortex-M4F unit-test images under QEMU and keep a tally.
#   QEMU="qemu-system-arm -M mps2-an386 ..." TIMEOUT=60 JOBS=2 firmware/run_fw_tests.sh img.elf...
# Each image prints "[fw] <suite>: N passed, N failed[, N skipped]" and exits with the
# number of failed tests (3 after a fault). JOBS images run at once (default 2); the
# lines come out in the order given. The closing line is "N passed, N failed" over all
# images; the counts also go to $BUILD/results/firmware.tally for `make test`'s total.
set -u
dir=${BUILD:-build}/results
mkdir -p "$dir"
jobs=${JOBS:-2}
echo "firmware-test: Cortex-M4F unit tests on QEMU mps2-an386 (timeout ${TIMEOUT}s each, ${jobs} at once)"
run_one() { # elf: runs it, leaves its log, status and milliseconds beside each other
    local name log start rc
    name=$(basename "$1" .elf)
    log="$dir/fw-$name.log"
    start=$(date +%s%N)
    timeout "$TIMEOUT" $QEMU -kernel "$1" >"$log" 2>&1
    rc=$?
    echo "$rc $(( ($(date +%s%N) - start) / 1000000 ))" > "$log.rc"
}
running=0
for elf in "$@"; do
    if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
    run_one "$elf" &
    running=$((running + 1))
done
wait
passed=0; failed=0; skipped=0; bad=()
for elf in "$@"; do
    name=$(basename "$elf" .elf)
    log="$dir/fw-$name.log"
    read -r rc ms < "$log.rc"
    line=$(grep -E '^\[fw\] .*: [0-9]+ passed, [0-9]+ failed' "$log" | tail -n1)
    p=$(sed -n 's/.*: \([0-9]*\) passed, \([0-9]*\) failed.*/\1/p' <<<"$line")
    f=$(sed -n 's/.*: \([0-9]*\) passed, \([0-9]*\) failed.*/\2/p' <<<"$line")
    k=$(sed -n 's/.*, \([0-9]*\) skipped.*/\1/p' <<<"$line")
    p=${p:-0}; f=${f:-0}; k=${k:-0}
    why=""
    if [ "$rc" -eq 124 ]; then why="timeout"; elif grep -q '^FAULT' "$log"; then why="fault"; fi
    # A crash, hang or a status that disagrees with the printed count counts as a failure.
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; [ -n "$why" ] || why="exit $rc"; fi
    if [ "$rc" -ne "$f" ] && [ -z "$why" ]; then why="exit $rc"; fi
    [ "$k" -eq 0 ] || why="${why:+$why, }$k skipped"
    passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + k))
    printf '  %-10s %-24s %4d passed %3d failed  %3d.%ds %s\n' "cortex-m4f" "$name" "$p" "$f" \
        $((ms / 1000)) $(((ms % 1000) / 100)) "$why"
    if [ "$f" -ne 0 ]; then
        bad+=("$log")
        grep -E '^  FAIL|^FAULT' "$log" | head -20 | sed 's/^/      /'
    fi
done
echo "$passed $failed" > "$dir/firmware.tally"
if [ "$skipped" -gt 0 ]; then echo "firmware-test: ${#@} images, $skipped tests skipped"; else echo "firmware-test: ${#@} images"; fi
echo "${passed} passed, ${failed} failed"
[ "$failed" -eq 0 ] || { echo "logs: ${bad[*]}"; exit 1; }
