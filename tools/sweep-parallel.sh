#!/usr/bin/env bash
# A testbed sweep in N shards run by GNU parallel -- on this machine's cores, or on the
# ssh hosts of an --sshloginfile -- then merged into one set of results (docs/cluster.md).
#
#   tools/sweep-parallel.sh --map maps/circle8.json --samples 2000 --methods all --shards 16
#   tools/sweep-parallel.sh --map maps/circle8.json --samples 2000 --methods all --shards 16 \
#       --sshloginfile hosts.txt          # hosts that see this directory at the same path
#   tools/sweep-parallel.sh ... --only 5  # rerun shard 5 (same options), merge again
#
# Layout: OUT/shard-I/ (one testbed --sweep --shard I/N each), OUT/merged/ (testbed
# --merge of all N), OUT/parallel.joblog (GNU parallel's record of every shard job),
# OUT/sweep.args (the options, so a rerun cannot mix in shards of another sweep).
# Exit: the merge's (0 merged, 2 a shard failed or is missing: the merge names it and
# its ranks, 3 I/O), or 2 for bad options here.
set -euo pipefail

usage() {
    cat <<'EOF'
usage: tools/sweep-parallel.sh --map FILE [options]
  --map FILE           circle scenario to sweep (e.g. maps/circle4.json)
  --methods LIST       nspp, sda, roa, orca, a comma list or "all" (default: the map's)
  --samples S          S seeded configurations instead of all
  --seed N             sample seed (default: the testbed's, 2021)
  --steps N            tick budget per run
  --faults SPEC        passed to every shard's testbed --sweep as --faults SPEC
  --shards N           number of shards (default: this machine's cores)
  --out DIR            output directory (default build/sweep/<map file name>)
  --sshloginfile FILE  run the shards on these GNU parallel sshlogins ("4/host", ":" is
                       this machine); each must see this directory at the same path
                       relative to the home directory, with the testbed built
  --jobs J             shards at a time per host (GNU parallel -j; default one per core)
  --only LIST          rerun only these shards (comma list), then merge all N again
  --no-pictures        the merge draws no best/worst frame directories
  --testbed PATH       testbed binary (default build/testbed)
EOF
}
die() { echo "sweep-parallel: $*" >&2; exit 2; }
# Single-quote a word for the shell that runs each job (POSIX sh, local or remote).
q() { printf "'%s'" "${1//\'/\'\\\'\'}"; }
is_count() { [[ $1 =~ ^[1-9][0-9]*$ ]]; }

map="" methods="" samples="" seed="" steps="" faults="" shards="" out="" slf="" jobs="" only=""
pictures=1 testbed=build/testbed
while [ $# -gt 0 ]; do
    opt=$1
    case $opt in
        -h|--help) usage; exit 0 ;;
        --no-pictures) pictures=0; shift; continue ;;
    esac
    [ $# -ge 2 ] || die "$opt: needs an argument (try --help)"
    case $opt in
        --map) map=$2 ;;
        --methods) methods=$2 ;;
        --samples) samples=$2 ;;
        --seed) seed=$2 ;;
        --steps) steps=$2 ;;
        --faults) faults=$2 ;;
        --shards) shards=$2 ;;
        --out) out=$2 ;;
        --sshloginfile) slf=$2 ;;
        --jobs) jobs=$2 ;;
        --only) only=$2 ;;
        --testbed) testbed=$2 ;;
        *) die "$opt: unknown option (try --help)" ;;
    esac
    shift 2
done
[ -n "$map" ] || die "--map FILE is required (try --help)"
[ -r "$map" ] || die "--map $map: cannot read"
[ -x "$testbed" ] || die "--testbed $testbed: not an executable (make testbed)"
command -v parallel >/dev/null || die "GNU parallel is not installed (Debian: apt-get install parallel)"
shards=${shards:-$(nproc 2>/dev/null || echo 2)}
is_count "$shards" || die "--shards: expected a positive integer, got \"$shards\""
[ -z "$jobs" ] || is_count "$jobs" || die "--jobs: expected a positive integer, got \"$jobs\""
[ -z "$slf" ] || [ -r "$slf" ] || die "--sshloginfile $slf: cannot read"
out=${out:-build/sweep/$(basename "$map" .json)}

# The options every shard and the merge share; --faults and --steps only change runs.
sel=()
[ -z "$methods" ] || sel+=(--method "$methods")
[ -z "$samples" ] || sel+=(--samples "$samples")
[ -z "$seed" ] || sel+=(--seed "$seed")
run=()
[ -z "$steps" ] || run+=(--steps "$steps")
[ -z "$faults" ] || run+=(--faults "$faults")

list=()
if [ -n "$only" ]; then
    IFS=, read -r -a list <<<"$only"
    for i in "${list[@]}"; do
        is_count "$i" && [ "$i" -le "$shards" ] || die "--only: expected shard numbers 1..$shards, got \"$only\""
    done
else
    for ((i = 1; i <= shards; i++)); do list+=("$i"); done
fi

mkdir -p "$out"
args="map=$(realpath -- "$map") shards=$shards ${sel[*]:-} ${run[*]:-}"
if [ -n "$only" ]; then
    [ -f "$out/sweep.args" ] || die "--only: $out/sweep.args is missing: run the whole sweep first"
    [ "$(cat "$out/sweep.args")" = "$args" ] ||
        die "--only: $out holds a sweep with other options ($(cat "$out/sweep.args")); give the same ones"
else
    printf '%s\n' "$args" >"$out/sweep.args"
fi

# One job per shard: clear its directory (a failed rerun must not leave old rows),
# then one single-process testbed sweep of that shard.
cmd="rm -rf $(q "$out")/shard-{} && exec $(q "$testbed") $(q "$map") --sweep --shard {}/$shards"
for a in "${sel[@]}" "${run[@]}"; do cmd+=" $(q "$a")"; done
cmd+=" --jobs 1 --no-pictures --quiet --out $(q "$out")/shard-{}"
popts=(--will-cite --halt never --joblog "$out/parallel.joblog")
[ -z "$jobs" ] || popts+=(-j "$jobs")
[ -z "$slf" ] || popts+=(--sshloginfile "$slf" --workdir .)
failed=0
parallel "${popts[@]}" "$cmd" ::: "${list[@]}" || failed=$?
[ "$failed" -eq 0 ] || echo "sweep-parallel: $failed shard job(s) failed (see $out/parallel.joblog); merging to name them" >&2

dirs=()
for ((i = 1; i <= shards; i++)); do dirs+=("$out/shard-$i"); done
mopts=("${sel[@]}")
[ "$pictures" -eq 1 ] || mopts+=(--no-pictures)
rc=0
"$testbed" "$map" --merge "${dirs[@]}" "${mopts[@]}" --out "$out/merged" || rc=$?
if [ "$rc" -eq 2 ]; then
    echo "sweep-parallel: rerun the shards named above with: $0 <the same options> --only I[,J...]" >&2
fi
exit "$rc"
