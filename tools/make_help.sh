#!/usr/bin/env bash
# `make help`: every target with the `## ` comment line(s) above its rule, in the order
# of the Makefile and its fragments; then any phony target that has no such line.
#   tools/make_help.sh MAKE makefile...   (environment: BUILD, PREFIX, SCENARIO, FUZZ_SECONDS)
set -u
make=$1; shift
documented=$(awk -v build="${BUILD:-build}" -v prefix="${PREFIX:-/usr/local}" \
                 -v scenario="${SCENARIO:-maps/fig9.json}" -v fuzz="${FUZZ_SECONDS:-30}" '
    function expand(s) {
        gsub(/\$\(BUILD\)/, build, s); gsub(/\$\(PREFIX\)/, prefix, s)
        gsub(/\$\(SCENARIO\)/, scenario, s); gsub(/\$\(FUZZ_SECONDS\)/, fuzz, s)
        return s
    }
    /^## / { doc = doc (doc == "" ? "" : " ") substr($0, 4); next }
    doc != "" && /^[A-Za-z0-9_.%-]+[ \t]*::?([^=]|$)/ {
        t = $0; sub(/[ \t]*:.*/, "", t)
        if (!(t in seen)) { seen[t] = 1; printf "%s\t%s\n", t, expand(doc) }
    }
    { doc = "" }' "$@")
echo "make [TARGET] [VARIABLE=value ...]   (default: all)"
echo
awk -F'\t' '{ printf "  %-20s %s\n", $1, $2 }' <<<"$documented"
# Phony targets without a `## ` line (new ones land here until they get one).
phony=$("$make" -pRrq -f "$1" : 2>/dev/null | sed -n 's/^\.PHONY: //p' | tr ' ' '\n' | sort -u)
others=$(comm -23 <(grep -v -- '-table$' <<<"$phony" | grep . ) <(cut -f1 <<<"$documented" | sort -u) | tr '\n' ' ')
[ -n "${others// /}" ] && { echo; echo "  undocumented: $others"; }
echo
echo "  bench-NAME-table     any bench part, printed only (docs/benchmarks.md left as it is)"
echo
echo "Variables: BUILD=${BUILD:-build} (the whole tree), PREFIX=${PREFIX:-/usr/local}," \
     "SCENARIO=${SCENARIO:-maps/fig9.json}, JOBS (parallel builds), FUZZ_SECONDS=${FUZZ_SECONDS:-30}," \
     "CC, CXX, CROSS (arm-none-eabi-)."
