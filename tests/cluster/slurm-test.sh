#!/usr/bin/env bash
# make cluster-test: the sweep scripts on a real Slurm cluster of this one machine, and
# GNU parallel, against unsharded runs of the same sweeps (docs/cluster.md).
#
# Installs Debian's slurm-wlm, munge and parallel when missing (as root), starts munged,
# slurmctld and slurmd with a generated slurm.conf in a fresh temporary directory (their
# own ports, sockets, spool and state; nothing under /etc is changed), submits
#   A  tools/sweep.sbatch: circle4, every method, 4 shards + the merge job
#   B  tools/sweep.sbatch: circle8, 8 seeded samples, every method, 4 shards + merge
#   C  the one-line job script of docs/cluster.md: circle8 as a 0-based array
#      (--array=0-3, testbed --shard-from-env) + a merge job with afterok
#   D  as A with a testbed that fails in array task 3: the merge job must fail with
#      exit 2 naming shard 3/4, then `--only 3 --wait` reruns it and the merge succeeds
# waits for them (at most CLUSTER_TEST_BOUND seconds, default 120), and checks that every
# merged runs.csv, runs.jsonl and summary.json is byte-identical to the unsharded run
# (summary.txt too, but for its last line, which gives the run time or the shard count).
# Then tools/sweep-parallel.sh on this machine for circle4 and circle8 the same way.
# Every daemon is stopped on the way out, also on failure or ^C (trap): the cluster's
# jobs are cancelled, `scontrol shutdown`, then the daemons' pids are waited for.
set -euo pipefail
cd "$(dirname "$0")/../.."

TB=${TESTBED:-build/testbed}
BOUND=${CLUSTER_TEST_BOUND:-120}
t_start=$(date +%s)
say() { printf 'cluster-test: %s\n' "$*"; }
fail() { printf 'cluster-test: FAIL: %s\n' "$*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || fail "needs root (apt-get, and slurmd starts the jobs' processes)"
[ -x "$TB" ] || fail "$TB missing (make testbed)"
tests/deps.sh "parallel" "slurm-wlm munge" || fail "cannot install slurm-wlm, munge, parallel"
t_deps=$(date +%s)

T=$(mktemp -d /tmp/nspp-cluster.XXXXXX)
W=$T/work
chmod 0755 "$T" # munged wants its socket directory searchable by all
mkdir -p "$W" "$T/state" "$T/spool"
export SLURM_CONF=$T/slurm.conf
unset NSPP_SHARD SLURM_JOB_ID SLURM_ARRAY_TASK_ID

# The slurmstepd processes already running (none, normally): ours are the others.
steps_before=$(ps -eo pid=,comm= | awk '$2 == "slurmstepd" {print $1}' | sort)

# The daemons run in the foreground as children of this script, so their pids are known
# from the start (pid files disappear while a daemon shuts down, before it has exited).
munged_pid="" ctld_pid="" slurmd_pid=""
daemon_pids() { echo $slurmd_pid $ctld_pid $munged_pid; }
alive() { kill -0 "$1" 2>/dev/null; }
stop_pid() { # pid grace: wait grace tenths of a second, then TERM, then KILL
    local n
    for ((n = 0; n < $2 + 50; n++)); do
        alive "$1" || return 0
        [ "$n" -eq "$2" ] && kill -TERM "$1" 2>/dev/null
        sleep 0.1
    done
    kill -KILL "$1" 2>/dev/null
}
cleanup() {
    local rc=$? p n
    set +e
    trap - EXIT INT TERM
    if [ -n "$ctld_pid" ] && alive "$ctld_pid"; then
        squeue -h -o %i 2>/dev/null | xargs -r scancel 2>/dev/null
        for ((n = 0; n < 20; n++)); do
            [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
            sleep 0.5
        done
        scontrol shutdown >/dev/null 2>&1
    fi
    for p in $slurmd_pid $ctld_pid; do stop_pid "$p" 50; done
    [ -z "$munged_pid" ] || stop_pid "$munged_pid" 0
    # slurmstepd of our jobs that outlived slurmd (by pid, none that were there before).
    for p in $(ps -eo pid=,comm= | awk '$2 == "slurmstepd" {print $1}' | sort); do
        grep -qx "$p" <<<"$steps_before" || kill -KILL "$p" 2>/dev/null
    done
    local left=""
    for p in $(daemon_pids); do alive "$p" && left+=" $p"; done
    if [ -n "$left" ]; then
        echo "cluster-test: FAIL: processes still running:$left" >&2
        rc=1
    fi
    if [ "$rc" -ne 0 ]; then
        echo "cluster-test: logs kept in $T" >&2
        for f in "$T"/slurmctld.log "$T"/slurmd.log "$T"/munged.log; do
            [ -f "$f" ] && { echo "---- $f (last lines)" >&2; tail -n 15 "$f" >&2; }
        done
    else
        rm -rf "$T"
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---------------------------------------------------------------- the reference runs
say "unsharded reference runs"
"$TB" maps/circle4.json --sweep --method all --no-pictures --quiet --jobs 2 --out "$W/ref4"
"$TB" maps/circle8.json --sweep --method all --samples 8 --no-pictures --quiet --jobs 2 --out "$W/ref8"

# ---------------------------------------------------------------- a one-node cluster
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() {
    local p
    for ((p = $1; p < $1 + 200; p++)); do
        port_free "$p" && { echo "$p"; return; }
    done
    fail "no free port from $1"
}
ctld_port=$(pick_port $((20000 + $$ % 20000)))
slurmd_port=$(pick_port $((ctld_port + 1)))
host=$(hostname -s)
cpus=$(nproc)

dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 status=none
chmod 0400 "$T/munge.key"
munged -F --key-file="$T/munge.key" --socket="$T/munge.socket" --pid-file="$T/munged.pid" \
    --log-file="$T/munged.log" --seed-file="$T/munged.seed" >"$T/munged.out" 2>&1 &
munged_pid=$!
for ((n = 0; n < 50; n++)); do
    [ -S "$T/munge.socket" ] && break
    alive "$munged_pid" || fail "munged did not start: $(cat "$T/munged.out")"
    sleep 0.1
done
[ -S "$T/munge.socket" ] || fail "munged made no socket in 5 s"

cat >"$SLURM_CONF" <<EOF
# Generated by tests/cluster/slurm-test.sh: one node, this machine.
ClusterName=nspp-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge.socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
# The main loop every second (default 60): a task waits ~3 s for a free CPU otherwise.
SchedulerParameters=sched_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=sweep Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -c -f "$SLURM_CONF" >"$T/slurmctld.out" 2>&1 &
ctld_pid=$!
slurmd -D -f "$SLURM_CONF" -N "$host" >"$T/slurmd.out" 2>&1 &
slurmd_pid=$!
for ((n = 0; n < 60; n++)); do
    st=$(sinfo -h -o %t 2>/dev/null || true)
    [ "$st" = idle ] && break
    alive "$ctld_pid" || fail "slurmctld exited: $(tail -n 3 "$T/slurmctld.out" "$T/slurmctld.log" 2>&1)"
    alive "$slurmd_pid" || fail "slurmd exited: $(tail -n 3 "$T/slurmd.out" "$T/slurmd.log" 2>&1)"
    sleep 0.5
done
[ "${st:-}" = idle ] || fail "the node did not come up (sinfo: ${st:-nothing})"
t_up=$(date +%s)
say "cluster up: $host, $cpus CPUs, slurmctld :$ctld_port, slurmd :$slurmd_port ($((t_up - t_deps)) s)"

# ---------------------------------------------------------------- submissions
jobs_of() { sed -n 's/^jobs: //p' "$1"; }
tools/sweep.sbatch --map maps/circle4.json --methods all --shards 4 --no-pictures \
    --out "$W/A" >"$W/A.submit"
tools/sweep.sbatch --map maps/circle8.json --methods all --samples 8 --shards 4 --no-pictures \
    --out "$W/B" >"$W/B.submit"
# C: the one-line job script of docs/cluster.md, as a 0-based array.
cat >"$W/c8.sbatch" <<EOF
#!/bin/sh
#SBATCH --array=0-3
exec $PWD/$TB maps/circle8.json --sweep --shard-from-env --method all --samples 8 --no-pictures --quiet --out $W/C/shard-\$SLURM_ARRAY_TASK_ID
EOF
c=$(sbatch --parsable --output="$W/c8-%a.log" "$W/c8.sbatch")
c=${c%%;*}
cm=$(sbatch --parsable --dependency="afterok:$c" --output="$W/c8-merge.log" --wrap \
    "$PWD/$TB maps/circle8.json --merge $W/C/shard-0 $W/C/shard-1 $W/C/shard-2 $W/C/shard-3 --samples 8 --no-pictures --quiet --out $W/C/merged")
cm=${cm%%;*}
# D: array task 3 fails (exit 3 before any run), like a node lost mid-job.
cat >"$W/flaky" <<EOF
#!/bin/sh
[ "\${SLURM_ARRAY_TASK_ID:-}" = 3 ] && { echo "flaky: array task 3 fails" >&2; exit 3; }
exec $PWD/$TB "\$@"
EOF
chmod +x "$W/flaky"
tools/sweep.sbatch --map maps/circle4.json --methods all --shards 4 --no-pictures \
    --testbed "$W/flaky" --out "$W/D" >"$W/D.submit"
read -r a am <<<"$(jobs_of "$W/A.submit")"
read -r b bm <<<"$(jobs_of "$W/B.submit")"
read -r d dm <<<"$(jobs_of "$W/D.submit")"
[ -n "${am:-}" ] && [ -n "${bm:-}" ] && [ -n "${dm:-}" ] || fail "sweep.sbatch printed no job ids"
say "submitted: A array $a merge $am, B $b/$bm, C $c/$cm, D $d/$dm"

wait_idle() { # every job of the cluster has ended, within BOUND seconds
    local t0 q
    t0=$(date +%s)
    while q=$(squeue -h -o '%i %T %r'); [ -n "$q" ]; do
        [ $(($(date +%s) - t0)) -lt "$BOUND" ] || fail "jobs still queued after $BOUND s: $(echo $q)"
        sleep 0.5
    done
}
wait_idle
t_jobs=$(date +%s)
say "all jobs ended ($((t_jobs - t_up)) s)"

# ---------------------------------------------------------------- checks
job_field() { scontrol -o show job "$1" | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n1; }
expect_job() { # id state exit
    local s e
    s=$(job_field "$1" JobState)
    e=$(job_field "$1" ExitCode)
    [ "$s" = "$2" ] && [ "$e" = "$3" ] || fail "job $1: $s exit $e, expected $2 exit $3"
}
same_as() { # merged reference
    local f
    for f in runs.csv runs.jsonl summary.json; do
        cmp -s "$1/$f" "$2/$f" || fail "$1/$f differs from the unsharded $2/$f"
    done
    cmp -s <(sed '$d' "$1/summary.txt") <(sed '$d' "$2/summary.txt") ||
        fail "$1/summary.txt differs from the unsharded $2/summary.txt"
    [ "$(wc -l <"$1/runs.csv")" -gt 1 ] || fail "$1/runs.csv is empty"
}
for t in 1 2 3 4; do
    expect_job "${a}_$t" COMPLETED 0:0
    [ -s "$W/A/shard-$t/runs.csv" ] || fail "A: no shard-$t/runs.csv"
done
expect_job "$am" COMPLETED 0:0
same_as "$W/A/merged" "$W/ref4"
expect_job "$bm" COMPLETED 0:0
same_as "$W/B/merged" "$W/ref8"
for t in 0 1 2 3; do expect_job "${c}_$t" COMPLETED 0:0; done
expect_job "$cm" COMPLETED 0:0
same_as "$W/C/merged" "$W/ref8"
grep -q '"shard":"1/4"' "$W/C/shard-0/summary.json" || fail "C: array task 0 was not shard 1/4"
grep -q '"shard":"4/4"' "$W/C/shard-3/summary.json" || fail "C: array task 3 was not shard 4/4"
say "A (circle4 x 4 methods), B and C (circle8, 8 samples x 4 methods; C 0-based) merged = unsharded"

expect_job "${d}_3" FAILED 3:0
expect_job "$dm" FAILED 2:0
dlog=$W/D/logs/merge.$dm.log
grep -q 'shard 3/4 (ranks 3..3): 4 of 4 runs missing' "$dlog" || fail "D: the merge log does not name shard 3/4: $(cat "$dlog")"
grep -q 'shard-3/runs.csv' "$dlog" || fail "D: the merge log does not name the shard-3 directory"
if grep -q 'shard [124]/4 (' "$dlog"; then fail "D: the merge names a shard that ran"; fi
[ ! -e "$W/D/merged/runs.csv" ] || fail "D: the failed merge wrote $W/D/merged/runs.csv"
timeout "$BOUND" tools/sweep.sbatch --map maps/circle4.json --methods all --shards 4 --no-pictures \
    --out "$W/D" --only 3 --wait >"$W/D.rerun" || fail "D: rerun of shard 3 + merge: exit $? ($(cat "$W/D.rerun"))"
same_as "$W/D/merged" "$W/ref4"
t_rerun=$(date +%s)
say "D: failed shard named by the merge (exit 2), rerun with --only 3, merged = unsharded ($((t_rerun - t_jobs)) s)"

# ---------------------------------------------------------------- GNU parallel (local)
tools/sweep-parallel.sh --map maps/circle4.json --methods all --shards 4 --no-pictures \
    --out "$W/P4" >"$W/P4.log" 2>&1 || fail "sweep-parallel circle4: $(tail -n 5 "$W/P4.log")"
same_as "$W/P4/merged" "$W/ref4"
tools/sweep-parallel.sh --map maps/circle8.json --methods all --samples 8 --shards 4 --no-pictures \
    --out "$W/P8" >"$W/P8.log" 2>&1 || fail "sweep-parallel circle8: $(tail -n 5 "$W/P8.log")"
same_as "$W/P8/merged" "$W/ref8"
t_end=$(date +%s)
say "GNU parallel: circle4 and circle8 merged = unsharded ($((t_end - t_rerun)) s)"
say "passed in $((t_end - t_start)) s (packages $((t_deps - t_start)) s, cluster start $((t_up - t_deps)) s, jobs $((t_jobs - t_up)) s)"
