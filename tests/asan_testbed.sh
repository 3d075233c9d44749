#!/usr/bin/env bash
# The testbed program under ASan+UBSan (build/testbed-asan, `make asan-testbed`) on
# untrusted input, as docs/untrusted-input.md promises:
#   - every scenario of the bad-scenario corpus tests/data/bad_*.json, as a run and as a
#     sweep: exit 2, exactly one line on stderr, nothing on stdout, no file written;
#   - hostile sweep and merge arguments (a 21-robot sweep without --samples, a huge
#     --samples, an --out longer than the limit, a scenario name that climbs out of
#     build/sweep/, corrupt runs.csv files): exit 2, one line, nothing written outside
#     the directory the user named;
#   - a small sweep with pictures (physics, rendering, worker processes): exit 0.
# Any sanitizer report fails its case (a sanitizer report is more than one line, and
# its exit code is not 2); so is a message that is not plain UTF-8 text. Every case
# runs in a fresh empty working directory, which must stay empty unless the case is
# meant to write there.
# Prints cmocka-style "[  PASSED  ] N test(s)." / "[  FAILED  ] N test(s)" on stderr for
# tests/run_tests.sh.
set -u
build=${BUILD:-build}
root=$(pwd)
bin=$root/$build/testbed-asan
[ -x "$bin" ] || { echo "asan_testbed: $bin missing (make asan-testbed)" >&2; echo "[  FAILED  ] 1 test(s)" >&2; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:exitcode=99
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=99
export LSAN_OPTIONS=suppressions=$root/tests/lsan_osmesa.supp:print_suppressions=0
tmp=$(mktemp -d "${TMPDIR:-/tmp}/nspp_asan_tb.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
case_no=0
results=$tmp/results      # one line per case: "pass NAME" or "fail NAME"; cases may run in parallel
: >"$results"

pass() { echo "pass $1" >>"$results"; }
fail() { { echo "FAIL $1: $2"; sed 's/^/    | /' "$3" | head -15; } >&2; echo "fail $1" >>"$results"; }

# expect_bad NAME ARGS...: exit 2, one line on stderr, empty stdout, nothing written in
# the case's working directory (nor in $tmp/outside, which stands for the rest of the disk).
expect_bad() {
    local name=$1; shift
    case_no=$((case_no + 1))
    local wd=$tmp/case$case_no out=$tmp/case$case_no.out err=$tmp/case$case_no.err
    mkdir -p "$wd"
    (cd "$wd" && "$bin" "$@" >"$out" 2>"$err"); local rc=$?
    local lines; lines=$(wc -l <"$err")
    if [ "$rc" -ne 2 ]; then fail "$name" "exit $rc, expected 2" "$err"
    elif [ "$lines" -ne 1 ]; then fail "$name" "$lines lines on stderr, expected 1" "$err"
    elif [ -s "$out" ]; then fail "$name" "wrote to stdout" "$out"
    elif ! iconv -f UTF-8 -t UTF-8 "$err" >/dev/null 2>&1 || tr -d '\n' <"$err" | LC_ALL=C grep -q '[[:cntrl:]]'; then
        fail "$name" "the message is not plain UTF-8 text (raw input bytes or controls)" "$err"
    elif [ -n "$(ls -A "$wd")" ] || [ -e "$tmp/outside" ]; then
        fail "$name" "wrote files: $(cd "$wd" && find . -mindepth 1 | head -3 | tr '\n' ' ')" "$err"
    else pass "$name"; fi
    rm -rf "$wd"
}

# expect_rejected_runs NAME FILE: a scenario the loader accepts but the library refuses
# (nspp_fleet_init: NSPP_ERR_CAPACITY) is, as a sweep, a sweep whose every run has a
# non-zero status: exit 0, output only in --out, every row's status != 0.
expect_rejected_runs() {
    local name=$1 f=$2
    case_no=$((case_no + 1))
    local wd=$tmp/case$case_no err=$tmp/case$case_no.err
    mkdir -p "$wd"
    (cd "$wd" && "$bin" "$f" --sweep --quiet --jobs 1 --out swept >/dev/null 2>"$err"); local rc=$?
    local ok_rows; ok_rows=$(awk -F, 'NR > 1 && $4 == 0' "$wd/swept/runs.csv" 2>/dev/null | wc -l)
    if [ "$rc" -ne 0 ]; then fail "$name" "exit $rc, expected 0" "$err"
    elif [ "$(ls -A "$wd")" != "swept" ] || [ -e "$tmp/outside" ]; then fail "$name" "wrote beside --out" "$err"
    elif [ ! -s "$wd/swept/runs.csv" ] || [ "$ok_rows" -ne 0 ]; then fail "$name" "$ok_rows runs ran" "$err"
    elif grep -q 'Sanitizer\|runtime error' "$err"; then fail "$name" "sanitizer report" "$err"
    else pass "$name"; fi
    rm -rf "$wd"
}

# 1. The bad-scenario corpus, as a single run and as a sweep (refused by the loader:
#    exit 2; refused by the library for every configuration: runs with that status).
corpus_case() {
    local f=$1 b; b=$(basename "$f" .json)
    case_no=$2
    expect_bad "$b" "$f" --quiet
    case_no=$3
    if grep -q 'rejected by nspp_' "$tmp/case$(($2 + 1)).err" 2>/dev/null; then
        expect_rejected_runs "$b --sweep" "$f"
    else
        expect_bad "$b --sweep" "$f" --sweep --quiet --jobs 1 --out swept
    fi
}
for f in "$root"/tests/data/bad_*.json; do   # two at a time (two cores)
    corpus_case "$f" $((case_no + 1)) $((case_no + 2)) &
    case_no=$((case_no + 4))
    [ "$(jobs -rp | wc -l)" -ge 2 ] && wait -n
done
wait

# 2. Hostile sweep arguments on valid scenarios.
c4=$root/maps/circle4.json
expect_bad "21 robots without --samples" "$root/tests/data/sweep_circle21.json" --sweep --method all --out o
expect_bad "16 robots without --samples" "$root/maps/circle16.json" --sweep --out o
expect_bad "huge --samples x all methods" "$root/maps/circle32.json" --sweep --method all \
    --samples 9223372036854775807 --out o
expect_bad "--out longer than the limit" "$c4" --sweep --out "$(printf 'd%.0s' $(seq 1 1024))"
expect_bad "--out empty" "$c4" --sweep --out ""
expect_bad "--frames longer than the limit" "$c4" --frames "$(printf 'f%.0s' $(seq 1 1100))"
expect_bad "--shard 3/2" "$c4" --sweep --shard 3/2 --out o
expect_bad "--samples 0" "$c4" --sweep --samples 0 --out o

# 3. A scenario name that climbs out of build/sweep/: the default directory stays
#    build/sweep/<sanitised name> inside the working directory.
case_no=$((case_no + 1))
wd=$tmp/case$case_no/a/b
mkdir -p "$wd"
sed 's|"name": "circle4"|"name": "/../../../../outside/ESCAPED"|' "$c4" >"$tmp/escape.json"
(cd "$wd" && "$bin" "$tmp/escape.json" --sweep --method roa --jobs 2 --no-pictures --quiet \
    >"$tmp/out" 2>"$tmp/err"); rc=$?
made=$(cd "$wd" && find . -mindepth 1 -maxdepth 3 -type d | sort | tr '\n' ' ')
if [ "$rc" -ne 0 ]; then fail "escaping name" "exit $rc, expected 0" "$tmp/err"
elif [ -e "$tmp/outside" ] || [ -e "$tmp/case$case_no/outside" ] || [ -e "$tmp/case$case_no/a/outside" ]; then
    fail "escaping name" "wrote outside build/sweep/" "$tmp/err"
elif [ "$made" != "./build ./build/sweep ./build/sweep/_.._.._.._.._outside_ESCAPED " ]; then
    fail "escaping name" "directories: $made" "$tmp/err"
elif [ ! -s "$wd/build/sweep/_.._.._.._.._outside_ESCAPED/runs.csv" ]; then
    fail "escaping name" "no runs.csv in the sanitised directory" "$tmp/err"
else pass "escaping name"; fi

# 4. A small sweep with pictures (physics, rendering, workers): exit 0, six runs, the
#    best and worst frame directories. Then corrupt copies of its runs.csv for --merge.
sw=$tmp/sweep4
"$bin" "$c4" --sweep --method nspp --jobs 2 --steps 3000 --out "$sw" --quiet >"$tmp/out" 2>"$tmp/err"; rc=$?
rows=$(grep -c '^nspp,' "$sw/runs.csv" 2>/dev/null)
pics=$(find "$sw" -name final.png 2>/dev/null | wc -l)
if [ "$rc" -ne 0 ] || [ "${rows:-0}" -ne 6 ] || [ "$pics" -lt 1 ] || [ -s "$tmp/err" ]; then
    fail "small sweep" "exit $rc, $rows rows, $pics pictures" "$tmp/err"
else pass "small sweep"; fi

m=$tmp/merge
mkdir -p "$m/ok" "$m/nul" "$m/dir/runs.csv" "$m/rank" "$m/nan" "$m/big" "$m/empty" "$m/count"
cp "$sw/runs.csv" "$m/ok/runs.csv"
{ head -1 "$sw/runs.csv"; printf '\0'; tail -n +2 "$sw/runs.csv"; } >"$m/nul/runs.csv"
sed '2s/^nspp,1234,0,/nspp,1234,,/' "$sw/runs.csv" >"$m/rank/runs.csv"
sed '2s/^\(nspp,1234,0,0,[0-9]*,4,\)[^,]*/\1nan/' "$sw/runs.csv" >"$m/nan/runs.csv"
sed '2s/^\(nspp,1234,0,0,[0-9]*,4,\)[^,]*/\11e40/' "$sw/runs.csv" >"$m/big/runs.csv"
sed '2s/^\(nspp,1234,0,0,\)[0-9]*/\1999/' "$sw/runs.csv" >"$m/count/runs.csv"
: >"$m/empty/runs.csv"
for k in nul dir rank nan big count empty; do
    expect_bad "merge: $k runs.csv" "$c4" --merge "$m/$k" --out merged --no-pictures --quiet
done
case_no=$((case_no + 1))
"$bin" "$c4" --merge "$m/ok" --out "$m/merged" --no-pictures --quiet >"$tmp/out" 2>"$tmp/err"; rc=$?
if [ "$rc" -ne 0 ] || ! cmp -s "$m/merged/runs.csv" "$sw/runs.csv"; then
    fail "merge: intact runs.csv" "exit $rc or runs.csv differs" "$tmp/err"
else pass "merge: intact runs.csv"; fi

passed=$(grep -c '^pass ' "$results"); failed=$(grep -c '^fail ' "$results")
echo "asan_testbed: $passed passed, $failed failed" >&2
[ "$passed" -gt 0 ] && echo "[  PASSED  ] $passed test(s)." >&2
[ "$failed" -gt 0 ] && echo "[  FAILED  ] $failed test(s), listed above" >&2
[ "$failed" -eq 0 ]
