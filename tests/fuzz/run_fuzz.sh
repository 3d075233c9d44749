#!/usr/bin/env bash
# Run each libFuzzer target for a fixed time: tests/fuzz/run_fuzz.sh BUILD SECONDS TARGET...
# Per target: executions, coverage, result. Exit 1 when any target found a crash
# (its input is kept in BUILD/fuzz/crashes/TARGET-crash-*).
build=$1; secs=$2; shift 2
fail=0
mkdir -p "$build/fuzz/crashes"
for t in "$@"; do
    bin=$build/fuzz/fuzz_$t
    work=$build/fuzz/corpus/$t            # grows; the seed directories are only read
    mkdir -p "$work"
    seeds=()
    [ -d "tests/fuzz/corpus/$t" ] && seeds+=("tests/fuzz/corpus/$t")
    case $t in
        scenario) seeds+=(maps tests/data) ;;
    esac
    log=$build/fuzz/$t.log
    "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$build/fuzz/crashes/$t-" "$work" "${seeds[@]}" >"$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
    ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
    if [ "$rc" -eq 0 ]; then res=ok; else
        res="CRASH (rc $rc): $(grep -o "$build/fuzz/crashes/$t-[^ ]*" "$log" | tail -1)"
        fail=1
    fi
    printf 'fuzz %-9s %10s execs %7s exec/s  cov %6s  ft %6s  %s\n' \
        "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$res"
    [ "$rc" -eq 0 ] || { grep -m1 -A25 'ERROR: \|==ERROR\|runtime error\|deadly signal\|fuzz oracle' "$log" | head -40; }
done
exit $fail
