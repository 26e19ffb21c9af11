#!/usr/bin/env bash
# A sharded `sdu sweep` under a real Slurm on this machine: a single-node cluster (slurmctld
# and slurmd on 127.0.0.1, munge for authentication, everything in a temporary folder);
# scripts/cluster/submit-sweep.sh (the scripts docs/cluster.md shows) submits a job array of
# 4 tasks `sdu sweep … --shard auto/4` (ids 1-4, so the SLURM_ARRAY_TASK_MIN offset is
# exercised) and the merge as a job that depends on it (--dependency=afterok); the merged
# CSV must equal the same sweep run directly, unsharded, byte for byte — first line
# included: the merge writes `shard=1/1 runs=0..T` with the sweep's hash, exactly the first
# line of the unsharded sweep. Then a 4-task array with a wrong N (`auto/3`) must be
# refused by every task (exit 2): Slurm's SLURM_ARRAY_TASK_COUNT is checked.
#
#   scripts/slurm-sweep-check.sh [SDU_BINARY]     # default: target/release/sdu
#
# Needs root: installs Debian's slurm-wlm and munge with apt-get when they are missing (no
# version pinned: the distribution's; the versions found are printed), runs the daemons as
# root without systemd or cgroups (proctrack/linuxproc, task/none), and stops them and
# removes the temporary folder on every exit.
# Exit codes: 0 the merge equals the unsharded sweep; 1 it does not, or a task did not run
# as expected; 2 could not set up (not root, no packages, a daemon that did not start, no
# binary; the reason is printed).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sdu=${1:-$root/target/release/sdu}
started=$(date +%s)

setup_failed() {
    echo "slurm-sweep-check: could not set up: $*" >&2
    exit 2
}
mismatch() {
    echo "slurm-sweep-check: FAIL: $*" >&2
    exit 1
}

[[ -x $sdu ]] || setup_failed "no sdu binary at $sdu (cargo build -p sdu-cli --release)"
sdu=$(cd "$(dirname "$sdu")" && pwd)/$(basename "$sdu")
[[ $(id -u) == 0 ]] || setup_failed "run as root (installs packages, runs slurmd and munged)"

# --- docs/cluster.md shows the scripts this check submits, unchanged -----------------------
if command -v python3 >/dev/null; then
    python3 - "$root" <<'PY' || mismatch "docs/cluster.md does not show the scripts of scripts/cluster/ as they are"
import pathlib, sys
root = pathlib.Path(sys.argv[1])
doc = (root / "docs/cluster.md").read_text()
stale = [f.name for f in sorted((root / "scripts/cluster").iterdir()) if f.read_text() not in doc]
for name in stale:
    print(f"slurm-sweep-check: docs/cluster.md: scripts/cluster/{name} differs from its copy", file=sys.stderr)
sys.exit(1 if stale else 0)
PY
else
    echo "== python3 missing: docs/cluster.md not compared with scripts/cluster/"
fi

# --- packages ------------------------------------------------------------------------------
need=()
for tool in slurmctld slurmd sbatch squeue scontrol munged; do
    command -v "$tool" >/dev/null || need+=("$tool")
done
if ((${#need[@]})); then
    echo "== installing slurm-wlm and munge (missing: ${need[*]})"
    t0=$(date +%s)
    export DEBIAN_FRONTEND=noninteractive
    # The packages' maintainer scripts would start the daemons with the distribution's
    # configuration; without an init system they cannot, so keep them from trying.
    policy=/usr/sbin/policy-rc.d
    made_policy=
    if [[ ! -e $policy ]]; then
        printf '#!/bin/sh\nexit 101\n' >"$policy" && chmod +x "$policy" && made_policy=1
    fi
    apt_install() { apt-get install -y -q --no-install-recommends slurm-wlm munge >/dev/null; }
    apt_install || { apt-get update -q >/dev/null && apt_install; }
    ok=$?
    [[ -n $made_policy ]] && rm -f "$policy"
    ((ok == 0)) || setup_failed "apt-get install slurm-wlm munge failed"
    echo "   installed in $(($(date +%s) - t0)) s"
fi
for tool in slurmctld slurmd sbatch squeue scontrol munged; do
    command -v "$tool" >/dev/null || setup_failed "$tool not found after installing slurm-wlm and munge"
done
echo "== versions: $(dpkg-query -W -f '${Package} ${Version}, ' slurm-wlm slurmctld slurmd slurm-client munge 2>/dev/null)$(slurmctld -V 2>&1), $(munged --version 2>&1 | head -n 1)"

# --- a cluster of one node in a temporary folder -------------------------------------------
work=$(mktemp -d /tmp/sdu-slurm-check.XXXXXX) || setup_failed "mktemp"
chmod 0755 "$work"
pids=()
cleanup() {
    local rc=$?
    trap - EXIT INT TERM
    if [[ -n ${SLURM_CONF:-} ]] && [[ -S $work/munge.socket ]]; then
        scancel --quiet --user=root >/dev/null 2>&1 || true
    fi
    local p
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    for _ in 1 2 3 4 5 6 7 8 9 10; do
        local alive=
        for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
        [[ -z $alive ]] && break
        sleep 0.5
    done
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
    if ((rc != 0)) && [[ -d $work ]]; then
        for log in munged slurmctld slurmd; do
            [[ -s $work/$log.log ]] || continue
            echo "--- last lines of $log.log" >&2
            tail -n 15 "$work/$log.log" >&2
        done
        for log in "$work"/jobs/*.log "$work"/shards/*.log; do
            [[ -s $log ]] || continue
            echo "--- $(basename "$log")" >&2
            tail -n 5 "$log" >&2
        done
    fi
    rm -rf "$work"
    echo "== slurm-sweep-check: exit $rc after $(($(date +%s) - started)) s"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 2' INT TERM
mkdir -p "$work"/{state,spool,shards,jobs,bad}

# Free TCP ports on the loopback for slurmctld and slurmd.
free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])' 2>/dev/null \
        || echo $((20000 + RANDOM % 20000))
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
[[ $ctld_port != "$slurmd_port" ]] || slurmd_port=$((ctld_port + 1))
host=$(hostname -s)

echo "== munge: a new key, munged on $work/munge.socket"
if command -v mungekey >/dev/null; then
    mungekey --create --keyfile="$work/munge.key" >/dev/null 2>&1 || setup_failed "mungekey --create"
else
    dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none || setup_failed "munge key"
fi
chmod 0400 "$work/munge.key"
munged --foreground --force --key-file="$work/munge.key" --socket="$work/munge.socket" \
    --pid-file="$work/munged.pid" --seed-file="$work/munged.seed" \
    --log-file="$work/munged.log" >>"$work/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S $work/munge.socket ]] && break; sleep 0.1; done
munge --socket="$work/munge.socket" -n </dev/null | unmunge --socket="$work/munge.socket" >/dev/null 2>&1 \
    || setup_failed "munged did not start or cannot encode and decode a credential"

cat >"$work/slurm.conf" <<EOF
ClusterName=sducheck
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# A container without systemd or a cgroup hierarchy of its own.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
DependencyParameters=kill_invalid_depend
MinJobAge=600
NodeName=sdunode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=1024 State=UNKNOWN
PartitionName=check Nodes=sdunode Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf
# This shell is no scheduler's task: only Slurm's own variables may reach the sweeps.
unset JOB_COMPLETION_INDEX SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_MAX \
    SLURM_ARRAY_TASK_COUNT SLURM_JOB_ID

echo "== slurmctld (port $ctld_port) and slurmd (port $slurmd_port) on 127.0.0.1"
slurmctld -D -c -f "$SLURM_CONF" >>"$work/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -N sdunode -f "$SLURM_CONF" >>"$work/slurmd.log" 2>&1 &
pids+=($!)
node_up=
for _ in $(seq 120); do
    state=$(sinfo -h -n sdunode -o '%T' 2>/dev/null || true)
    if [[ $state == idle* ]]; then node_up=1; break; fi
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || setup_failed "a daemon exited (pid $p)"; done
    sleep 0.25
done
[[ -n $node_up ]] || setup_failed "the node did not come up idle in 30 s (state: ${state:-none})"
echo "   node up after $(($(date +%s) - started)) s"

# --- the sweep, four shards and a merge, submitted by the scripts docs/cluster.md shows -----
sweep_args=(--concept coilover,airspring --form thesis --frame 1dof
    --param strut.coilover.stiffness_n_per_m=20000..60000:4
    --param strut.coilover.damping_n_s_per_m=500..3000:3
    --duration 0.5)
export SDU=$sdu
echo "== scripts/cluster/submit-sweep.sh 4 …: a 4-task array (ids 1-4) and the merge after it"
ids=$("$root/scripts/cluster/submit-sweep.sh" 4 "$work/shards" "${sweep_args[@]}") \
    || setup_failed "submit-sweep.sh: sbatch refused the jobs"
echo "   $ids"
array=$(sed -n 's/.*array=\([0-9]*\).*/\1/p' <<<"$ids")
merge=$(sed -n 's/.*merge=\([0-9]*\).*/\1/p' <<<"$ids")
[[ -n $array && -n $merge ]] || setup_failed "submit-sweep.sh printed no job ids: $ids"

echo "== the same sweep run directly, unsharded (while the cluster works)"
"$sdu" sweep "${sweep_args[@]}" --no-progress --out "$work/direct.csv" >/dev/null \
    || setup_failed "the unsharded sweep failed (exit $?)"

# The state of job $1 (one line per array task); waits until none is pending or running.
wait_done() {
    local id=$1 states
    for _ in $(seq 600); do
        states=$(squeue -h -j "$id" -o '%T' 2>/dev/null || true)
        [[ -z $states ]] && return 0
        sleep 0.2
    done
    setup_failed "job $id still queued or running after 120 s: $(squeue -h -j "$id" -o '%i %T %r')"
}
# JobState and ExitCode of every record of job $1 (array tasks included), one per line.
job_states() {
    scontrol -o show job "$1" | grep -o 'ArrayTaskId=[^ ]*\|JobState=[^ ]*\|ExitCode=[^ ]*' \
        | paste -d ' ' - - - 2>/dev/null || scontrol -o show job "$1"
}
wait_done "$array"
wait_done "$merge"
echo "   array $array:"
job_states "$array" | sed 's/^/     /'
echo "   merge $merge: $(scontrol -o show job "$merge" | grep -o 'JobState=[^ ]* \|ExitCode=[^ ]*' | tr -d '\n')"
bad_tasks=$(job_states "$array" | grep -vc 'JobState=COMPLETED.*ExitCode=0:0' || true)
((bad_tasks == 0)) || mismatch "$bad_tasks of the 4 array tasks did not complete with exit 0"
scontrol -o show job "$merge" | grep -q 'JobState=COMPLETED .*ExitCode=0:0' \
    || mismatch "the merge job did not complete with exit 0"
for i in 1 2 3 4; do
    [[ -s $work/shards/shard-$i.csv ]] || mismatch "array task $i wrote no shard-$i.csv"
    head -n 1 "$work/shards/shard-$i.csv" | grep -q " shard=$i/4 " \
        || mismatch "shard-$i.csv (array task $i) is not shard $i/4: $(head -n 1 "$work/shards/shard-$i.csv")"
done
head -n 1 "$work/direct.csv"
rows=$(($(wc -l <"$work/direct.csv") - 2))
if ! cmp -s "$work/direct.csv" "$work/shards/all.csv"; then
    diff "$work/direct.csv" "$work/shards/all.csv" | head -n 10 >&2
    mismatch "the merge of the 4 Slurm shards differs from the unsharded sweep"
fi
echo "== PASS: the merge of 4 Slurm array tasks equals the unsharded sweep byte for byte ($rows runs)"

# --- a mis-sized array: SLURM_ARRAY_TASK_COUNT=4 against auto/3 ------------------------------
echo "== sbatch: a 4-task array with --shard auto/3: every task must refuse (exit 2)"
wrong=$(sbatch --parsable --array=0-3 --output="$work/jobs/wrong-%a.log" \
    "$root/scripts/cluster/sweep-shard.sbatch" 3 "$work/bad" "${sweep_args[@]}") \
    || setup_failed "sbatch of the mis-sized array was refused"
wrong=${wrong%%;*}
wait_done "$wrong"
refused=$(job_states "$wrong" | grep -c 'ExitCode=2:0' || true)
((refused == 4)) || mismatch "$refused of 4 mis-sized tasks exited 2: $(job_states "$wrong" | tr '\n' ';')"
grep -q 'SLURM_ARRAY_TASK_COUNT=4' "$work/jobs/wrong-0.log" \
    || mismatch "the refusal does not name SLURM_ARRAY_TASK_COUNT: $(cat "$work/jobs/wrong-0.log")"
[[ -z $(ls -A "$work/bad") ]] || mismatch "a refused task wrote a file: $(ls "$work/bad")"
echo "== PASS: each mis-sized task refused: $(head -n 1 "$work/jobs/wrong-0.log")"
exit 0
