#!/usr/bin/env bash
# Run cmocka test programs and keep a tally.
#   tests/run_tests.sh LABEL prog...   run each, print its failures, record counts
#   tests/run_tests.sh --total         print "N passed, N failed" over all recorded runs
# cmocka writes its "[  PASSED  ] N test(s)." summary to stderr; we read it from there.
set -u
dir=${BUILD:-build}/results
mkdir -p "$dir"
if [ "${1:-}" = "--total" ]; then
    p=0; f=0
    for t in "$dir"/*.tally; do
        [ -f "$t" ] || continue
        read -r a b < "$t"; p=$((p + a)); f=$((f + b))
    done
    echo "tests: all suites"
    echo "${p} passed, ${f} failed"
    [ "$f" -eq 0 ]
    exit
fi
label=$1; shift
passed=0; failed=0; bad=()
for prog in "$@"; do
    name=$(basename "$prog")
    log="$dir/$label-$name.log"
    start=$(date +%s%N)
    "$prog" >"$log" 2>&1
    rc=$?
    ms=$(( ($(date +%s%N) - start) / 1000000 ))
    secs="$((ms / 1000)).$(( (ms % 1000) / 100 ))"
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n1)
    fl=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n1)
    p=${p:-0}; fl=${fl:-0}
    if [ "$rc" -ne 0 ] && [ "$fl" -eq 0 ]; then fl=1; fi   # crashed or exited early
    passed=$((passed + p)); failed=$((failed + fl))
    printf '  %-12s %-28s %4d passed %3d failed  %6ss\n' "$label" "$name" "$p" "$fl" "$secs"
    if [ "$fl" -ne 0 ]; then bad+=("$log"); grep -E '^\[  (FAILED|ERROR)|^\[ +FAILED|error|Error|ERROR|runtime error|Sanitizer' "$log" | head -20 | sed 's/^/      /'; fi
done
echo "$passed $failed" > "$dir/$label.tally"
echo "$label: $passed passed, $failed failed"
[ "$failed" -eq 0 ] || { echo "logs: ${bad[*]}"; exit 1; }
