#!/usr/bin/env bash
#SBATCH --job-name=nspp-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
# A testbed sweep on a Slurm cluster: a job array with one shard per array task, and a
# merge job that starts when the array has ended (docs/cluster.md).
#
#   tools/sweep.sbatch --map maps/circle8.json --samples 2000 --methods all --shards 16
#   tools/sweep.sbatch ... --only 5     # resubmit shard 5 (same options) and the merge
#
# Run on a submit host, the script submits itself twice: `sbatch --array=1-N` (each task
# runs `testbed --sweep --shard-from-env` into OUT/shard-I) and `sbatch
# --dependency=afterany:<array>` (testbed --merge of all N into OUT/merged; afterany, so
# a failed shard is named in the merge log instead of the merge never starting).
# Logs: OUT/logs/. OUT/sweep.args keeps the options so a rerun cannot mix in shards of
# another sweep. Paths are made absolute: the cluster nodes must see them (a shared
# file system) and have the testbed's libraries installed.
# Exit on the submit host: 0 submitted (with --wait: the merge job's exit code: 0
# merged, 2 a shard failed or is missing), 2 bad options or sbatch refused.
set -euo pipefail

usage() {
    cat <<'EOF'
usage: tools/sweep.sbatch --map FILE [options]       (on a Slurm submit host)
  --map FILE        circle scenario to sweep (e.g. maps/circle4.json)
  --methods LIST    nspp, sda, roa, orca, a comma list or "all" (default: the map's)
  --samples S       S seeded configurations instead of all
  --seed N          sample seed (default: the testbed's, 2021)
  --steps N         tick budget per run
  --faults SPEC     passed to every shard's testbed --sweep as --faults SPEC
  --shards N        array tasks, one shard each (default 4)
  --cpus C          CPUs per shard task (sbatch --cpus-per-task, testbed --jobs; default 1)
  --out DIR         output directory (default build/sweep/<map file name>)
  --only LIST       resubmit only these shards (comma list) and a merge after them
  --sbatch "OPTS"   more sbatch options for every job, e.g. "--partition=long --time=2:00:00"
                    (or the SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT variables)
  --wait            wait for the merge job and exit with its exit code
  --no-pictures     the merge draws no best/worst frame directories
  --testbed PATH    testbed binary (default build/testbed)
EOF
}
die() { echo "sweep.sbatch: $*" >&2; exit 2; }
is_count() { [[ $1 =~ ^[1-9][0-9]*$ ]]; }

map="" methods="" samples="" seed="" steps="" faults="" shards=4 cpus=1 out="" only=""
sbopts="" wait=0 pictures=1 testbed=build/testbed
while [ $# -gt 0 ]; do
    opt=$1
    case $opt in
        -h|--help) usage; exit 0 ;;
        --no-pictures) pictures=0; shift; continue ;;
        --wait) wait=1; shift; continue ;;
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
        --cpus) cpus=$2 ;;
        --out) out=$2 ;;
        --only) only=$2 ;;
        --sbatch) sbopts=$2 ;;
        --testbed) testbed=$2 ;;
        *) die "$opt: unknown option (try --help)" ;;
    esac
    shift 2
done
[ -n "$map" ] || die "--map FILE is required (try --help)"
is_count "$shards" || die "--shards: expected a positive integer, got \"$shards\""
is_count "$cpus" || die "--cpus: expected a positive integer, got \"$cpus\""
out=${out:-build/sweep/$(basename "$map" .json)}

sel=()
[ -z "$methods" ] || sel+=(--method "$methods")
[ -z "$samples" ] || sel+=(--samples "$samples")
[ -z "$seed" ] || sel+=(--seed "$seed")
run=()
[ -z "$steps" ] || run+=(--steps "$steps")
[ -z "$faults" ] || run+=(--faults "$faults")

stage=${NSPP_SWEEP_STAGE:-}
if [ -z "$stage" ] && [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
    stage=shard # plain `sbatch --array=1-N tools/sweep.sbatch ...`
fi

# ---------------------------------------------------------------- in a job: one shard
if [ "$stage" = shard ]; then
    if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
        [ "${SLURM_ARRAY_TASK_COUNT:-}" = "$shards" ] ||
            die "this array has ${SLURM_ARRAY_TASK_COUNT:-?} tasks, not --shards $shards (rerun shards with --only I)"
        unset NSPP_SHARD # the array gives the shard
        i=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:?is not set by this Slurm} + 1))
    else
        [[ ${NSPP_SHARD:-} =~ ^[1-9][0-9]*/$shards$ ]] ||
            die "not an array task and no NSPP_SHARD=I/$shards (submit with tools/sweep.sbatch)"
        i=${NSPP_SHARD%/*}
    fi
    echo "sweep.sbatch: shard $i/$shards on $(hostname) (job ${SLURM_JOB_ID:-?})"
    rm -rf -- "$out/shard-$i" # a failed rerun must not leave the old rows behind
    exec "$testbed" "$map" --sweep --shard-from-env "${sel[@]}" "${run[@]}" \
        --jobs "${SLURM_CPUS_PER_TASK:-$cpus}" --no-pictures --quiet --out "$out/shard-$i"
fi

# ---------------------------------------------------------------- in a job: the merge
if [ "$stage" = merge ]; then
    dirs=()
    for ((i = 1; i <= shards; i++)); do dirs+=("$out/shard-$i"); done
    mopts=("${sel[@]}")
    [ "$pictures" -eq 1 ] || mopts+=(--no-pictures)
    echo "sweep.sbatch: merging $shards shards of $out on $(hostname) (job ${SLURM_JOB_ID:-?})"
    rc=0
    "$testbed" "$map" --merge "${dirs[@]}" "${mopts[@]}" --out "$out/merged" || rc=$?
    [ "$rc" -ne 2 ] ||
        echo "sweep.sbatch: resubmit the shards named above: tools/sweep.sbatch <the same options> --only I[,J...]" >&2
    exit "$rc"
fi
[ -z "$stage" ] || die "NSPP_SWEEP_STAGE=$stage: expected shard or merge"
# Not a stage: submit (on a submit host, or from inside a job such as an salloc shell).

# ---------------------------------------------------------------- submit host
command -v sbatch >/dev/null || die "sbatch not found: run this on a Slurm submit host"
[ -r "$map" ] || die "--map $map: cannot read"
[ -x "$testbed" ] || die "--testbed $testbed: not an executable (make testbed)"
map=$(realpath -- "$map")
testbed=$(realpath -- "$testbed")
mkdir -p -- "$out/logs"
out=$(realpath -- "$out")

list=()
if [ -n "$only" ]; then
    IFS=, read -r -a list <<<"$only"
    for i in "${list[@]}"; do
        is_count "$i" && [ "$i" -le "$shards" ] || die "--only: expected shard numbers 1..$shards, got \"$only\""
    done
fi
args="map=$map shards=$shards ${sel[*]:-} ${run[*]:-}"
if [ -n "$only" ]; then
    [ -f "$out/sweep.args" ] || die "--only: $out/sweep.args is missing: submit the whole sweep first"
    [ "$(cat "$out/sweep.args")" = "$args" ] ||
        die "--only: $out holds a sweep with other options ($(cat "$out/sweep.args")); give the same ones"
else
    printf '%s\n' "$args" >"$out/sweep.args"
fi

# What every job runs: this script with the same options, paths made absolute.
fwd=(--map "$map" --shards "$shards" --cpus "$cpus" --out "$out" --testbed "$testbed")
[ -z "$methods" ] || fwd+=(--methods "$methods")
[ -z "$samples" ] || fwd+=(--samples "$samples")
[ -z "$seed" ] || fwd+=(--seed "$seed")
[ -z "$steps" ] || fwd+=(--steps "$steps")
[ -z "$faults" ] || fwd+=(--faults "$faults")
[ "$pictures" -eq 1 ] || fwd+=(--no-pictures)
read -r -a extra <<<"$sbopts"
self=$(realpath -- "$0")
submit() { # sbatch ... -> job id (sbatch prints "id" or "id;cluster")
    local id
    id=$(sbatch --parsable "${extra[@]}" "$@") || die "sbatch refused the job"
    echo "${id%%;*}"
}

after=()
if [ -z "$only" ]; then
    a=$(submit --array="1-$shards" --cpus-per-task="$cpus" --job-name=nspp-sweep \
        --output="$out/logs/shard-%a.%A.log" --export=ALL,NSPP_SWEEP_STAGE=shard \
        "$self" "${fwd[@]}")
    after=("$a")
    echo "sweep.sbatch: array job $a: shards 1-$shards of $(basename "$map") into $out/shard-I"
else
    for i in "${list[@]}"; do
        a=$(submit --cpus-per-task="$cpus" --job-name="nspp-shard-$i" \
            --output="$out/logs/shard-$i.%j.log" \
            --export="ALL,NSPP_SWEEP_STAGE=shard,NSPP_SHARD=$i/$shards" "$self" "${fwd[@]}")
        after+=("$a")
        echo "sweep.sbatch: job $a: shard $i/$shards again into $out/shard-$i"
    done
fi
dep=$(IFS=:; echo "afterany:${after[*]}")
mopt=(--dependency="$dep" --job-name=nspp-merge --output="$out/logs/merge.%j.log"
      --export=ALL,NSPP_SWEEP_STAGE=merge)
if [ "$wait" -eq 0 ]; then
    m=$(submit "${mopt[@]}" "$self" "${fwd[@]}")
    echo "sweep.sbatch: merge job $m after them into $out/merged (log $out/logs/merge.$m.log)"
    echo "jobs: ${after[*]} $m"
    exit 0
fi
# --wait: sbatch returns when the merge job has ended, with its exit code.
echo "sweep.sbatch: waiting for the merge job into $out/merged (log $out/logs/merge.<job>.log)"
rc=0
sbatch --parsable --wait "${extra[@]}" "${mopt[@]}" "$self" "${fwd[@]}" >"$out/logs/merge.job" || rc=$?
m=$(cut -d';' -f1 "$out/logs/merge.job")
echo "sweep.sbatch: merge job ${m:-?} ended with exit code $rc (log $out/logs/merge.${m:-?}.log)"
echo "jobs: ${after[*]} ${m:-?}"
exit "$rc"
