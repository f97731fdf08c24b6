#!/usr/bin/env bash
# Runs examples/slurm against a real single-node Slurm cluster started here, in a temporary
# folder: munged with its own key, slurmctld and slurmd from a generated slurm.conf (this host,
# its CPUs, proctrack/linuxproc, task/none, no accounting, free ports). It submits the array job
# (TASKS tasks of RUNS runs each, from seed SEED0), the merge as a job depending on it
# (--dependency=afterok), waits, and checks that every task and the merge completed with exit
# code 0 and that the merged CSV is byte-identical to one `vds simulate` over all seeds. A path
# with spaces, quotes and $(...) in it is passed as an option and as the output folder, so a
# name that reached a shell unquoted would show. Then it submits an array whose tasks fail
# (an invalid option) and checks that they leave no part and that their merge is held.
#
# Usage: bash scripts/slurm_test.sh     (as root; installs slurm-wlm and munge when missing)
# Exit codes: 0 passed; 77 skipped: the daemons cannot run in this environment (the reason is
# printed); anything else: the test failed.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
SKIP=77
TASKS=4 RUNS=3 SEED0=101
sim_opts=(--distance 20)
started=$SECONDS

say() { echo "slurm_test: $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }
skip() { say "SKIPPED: $*" >&2; exit "$SKIP"; }
# wait_for SECONDS COMMAND...: polls COMMAND every 0.2 s until it succeeds; 1 on timeout
wait_for() {
  local deadline=$((SECONDS + $1)); shift
  until "$@" >/dev/null 2>&1; do
    (( SECONDS < deadline )) || return 1
    sleep 0.2
  done
}
# wait_daemon NAME PID SECONDS COMMAND...: like wait_for, but gives up at once when the daemon
# PID has exited; says why it gave up in $why
wait_daemon() {
  local name=$1 pid=$2 seconds=$3 deadline=$((SECONDS + $3)); shift 3
  until "$@" >/dev/null 2>&1; do
    if ! kill -0 "$pid" 2>/dev/null; then
      local rc=0; wait "$pid" || rc=$?
      why="$name exited with status $rc"; return 1
    fi
    (( SECONDS < deadline )) || { why="$name not ready within $seconds s"; return 1; }
    sleep 0.2
  done
}
job_done() { [ -z "$(squeue -h -j "$1" -o %i)" ]; }
log_tail() { [ -f "$1" ] && { echo "--- last lines of $1:"; tail -n 15 -- "$1"; } >&2 || true; }

[ "$(id -u)" -eq 0 ] || skip "needs root (the generated cluster runs SlurmUser=root)"
if ! bash scripts/deps.sh slurm; then
  for p in munged slurmctld slurmd sbatch; do
    command -v "$p" >/dev/null || skip "the Debian packages slurm-wlm and munge could not be installed ($p missing)"
  done
fi
for p in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$p" >/dev/null || fail "$p is missing after installing slurm-wlm and munge"
done
vds=$repo/build/vds
[ -x "$vds" ] || bash scripts/build.sh build >/dev/null
[ -x "$vds" ] || fail "$vds was not built"

# --- the temporary cluster -------------------------------------------------------------------
tmp=$(mktemp -d /tmp/vds-slurm.XXXXXX)
chmod 755 "$tmp" # munged needs every directory above its socket searchable by all

cleanup() {
  local rc=$?
  cd /
  # jobs still queued or running (after a timeout) are cancelled before their daemons stop
  local j p
  for j in ${merge_job:-} ${array_job:-}; do
    scancel --quiet "$j" >/dev/null 2>&1 || true
  done
  for j in ${merge_job:-} ${array_job:-}; do
    wait_for 15 job_done "$j" || say "job $j still listed after scancel" >&2
  done
  # the daemons are this script's only background jobs; one that exited was already reaped
  for p in $(jobs -p); do kill "$p" 2>/dev/null || true; done
  for p in $(jobs -p); do wait "$p" 2>/dev/null || true; done
  rm -rf -- "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
mkdir -m 700 "$tmp/munge"
mkdir -m 755 "$tmp/run"
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/work"

# munged with a key of its own, on a socket of its own (a system munged, if any, is untouched)
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
sock=$tmp/run/munge.socket
munged --foreground --key-file="$tmp/munge/munge.key" --socket="$sock" \
  --pid-file="$tmp/run/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/munge/munged.seed" 2>"$tmp/log/munged.err" &
munged_pid=$!
munge_works() { munge -n -S "$sock" | unmunge -S "$sock"; }
if ! wait_daemon munged "$munged_pid" 10 munge_works; then
  log_tail "$tmp/log/munged.err"; log_tail "$tmp/log/munged.log"
  skip "munged did not start: $why (no credential round trip on its socket)"
fi

# two free TCP ports on this host (a port that accepts a connection is taken)
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() {
  local p i
  for i in $(seq 50); do
    p=$((20000 + RANDOM % 40000))
    [ "$p" != "${1:-}" ] && port_free "$p" && { echo "$p"; return; }
  done
  return 1
}
ctld_port=$(pick_port) || skip "no free TCP port found for slurmctld"
slurmd_port=$(pick_port "$ctld_port") || skip "no free TCP port found for slurmd"

host=$(hostname -s)
cpus=$(slurmd -C 2>/dev/null | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -n 1)
[[ $cpus =~ ^[1-9][0-9]*$ ]] || cpus=$(nproc)
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" <<EOF
# generated by scripts/slurm_test.sh: one node, this host, no accounting, everything in $tmp
ClusterName=vdstest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
InactiveLimit=0
MinJobAge=600
KillWait=5
Waittime=0
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=vdstest Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
say "cluster in $tmp: node $host, $cpus CPUs, slurmctld port $ctld_port, slurmd port $slurmd_port"

slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
slurmctld_pid=$!
ctld_up() { [[ $(scontrol ping) == *UP* ]]; }
if ! wait_daemon slurmctld "$slurmctld_pid" 20 ctld_up; then
  log_tail "$tmp/log/slurmctld.out"; log_tail "$tmp/log/slurmctld.log"
  skip "slurmctld did not start: $why (scontrol ping never answered UP)"
fi
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
slurmd_pid=$!
node_idle() { [ "$(sinfo -h -n "$host" -o %T)" = idle ]; }
if ! wait_daemon slurmd "$slurmd_pid" 30 node_idle; then
  log_tail "$tmp/log/slurmd.out"; log_tail "$tmp/log/slurmd.log"; log_tail "$tmp/log/slurmctld.log"
  skip "slurmd did not start: $why (node $host: $(sinfo -h -n "$host" -o '%T %E' 2>&1), not idle)"
fi
say "node $host idle after $((SECONDS - started)) s"

# --- the study, as a user would submit it (examples/slurm/README.md) --------------------------
odd='dir with spaces, "quotes", $(touch PWNED) and `touch PWNED`'
mkdir -p "$tmp/work/$odd"
vehicle="$tmp/work/$odd/vehicle.json"
cp data/paper-4x4.json "$vehicle"
parts="$tmp/work/$odd/parts"
merged="$tmp/work/$odd/merged.csv"
cd "$tmp/work"
export VDS_BIN=$vds VDS_RUNS_PER_TASK=$RUNS VDS_SEED0=$SEED0 VDS_OUT_DIR=$parts
array_job=$(sbatch --parsable --array=0-$((TASKS - 1)) "$repo/examples/slurm/vds_array.sbatch" \
  "${sim_opts[@]}" --vehicle "$vehicle") || fail "sbatch of the array job failed"
merge_job=$(sbatch --parsable --dependency=afterok:"$array_job" "$repo/examples/slurm/merge.sh" \
  "$parts" "$TASKS" "$merged") || fail "sbatch of the merge job failed"
say "submitted array job $array_job ($TASKS tasks x $RUNS runs) and merge job $merge_job"

wait_for 120 job_done "$array_job" || fail "array job $array_job not finished within 120 s"
for (( k = 0; k < TASKS; k++ )); do
  info=$(scontrol -o show job "${array_job}_$k") || fail "no record of task ${array_job}_$k"
  [[ $info == *" JobState=COMPLETED "* && $info == *" ExitCode=0:0 "* ]] || {
    log_tail "$tmp/work/vds-mc-${array_job}_$k.log"
    fail "task $k: $(grep -o 'JobState=[^ ]*\|ExitCode=[^ ]*' <<<"$info" | tr '\n' ' ')"
  }
done
wait_for 60 job_done "$merge_job" || {
  say "merge job: $(scontrol -o show job "$merge_job" | grep -o 'JobState=[^ ]*\|Reason=[^ ]*' | tr '\n' ' ')" >&2
  fail "merge job $merge_job not finished within 60 s"
}
info=$(scontrol -o show job "$merge_job")
[[ $info == *" JobState=COMPLETED "* && $info == *" ExitCode=0:0 "* ]] || {
  log_tail "$tmp/work/vds-mc-merge-$merge_job.log"
  fail "merge job: $(grep -o 'JobState=[^ ]*\|ExitCode=[^ ]*' <<<"$info" | tr '\n' ' ')"
}
say "array and merge completed after $((SECONDS - started)) s"

# --- the check: one process over all seeds ----------------------------------------------------
"$vds" simulate "${sim_opts[@]}" --vehicle "$vehicle" --runs $((TASKS * RUNS)) --seed "$SEED0" \
  --csv "$tmp/work/all.csv" >/dev/null
[ -f "$merged" ] || fail "the merge job wrote no $merged"
[ "$(wc -l < "$merged")" -eq $((TASKS * RUNS + 1)) ] || fail "$merged has $(wc -l < "$merged") lines"
cmp -- "$merged" "$tmp/work/all.csv" ||
  fail "the merged parts differ from one vds simulate --runs $((TASKS * RUNS)) --seed $SEED0"
[ -z "$(find "$tmp" -name PWNED)" ] || fail "a file name was evaluated by a shell (PWNED exists)"

# --- a failing study: the tasks fail, no part is left, and the merge never runs ---------------
bad_parts="$tmp/work/bad-parts"
array_job=$(VDS_OUT_DIR=$bad_parts sbatch --parsable --array=0-1 \
  "$repo/examples/slurm/vds_array.sbatch" --distance -1) || fail "sbatch of the failing array failed"
merge_job=$(sbatch --parsable --dependency=afterok:"$array_job" "$repo/examples/slurm/merge.sh" \
  "$bad_parts" 2 "$tmp/work/bad.csv") || fail "sbatch of the second merge job failed"
wait_for 60 job_done "${array_job}_0" || fail "failing array job $array_job not finished within 60 s"
wait_for 60 job_done "${array_job}_1" || fail "failing array job $array_job not finished within 60 s"
for k in 0 1; do
  info=$(scontrol -o show job "${array_job}_$k")
  [[ $info == *" JobState=FAILED "* && $info == *" ExitCode=1:0 "* ]] ||
    fail "task $k with --distance -1: $(grep -o 'JobState=[^ ]*\|ExitCode=[^ ]*' <<<"$info" | tr '\n' ' ')"
  grep -q -- "--distance" "$tmp/work/vds-mc-${array_job}_$k.log" ||
    fail "the log of task $k does not name the bad option"
done
never() { [[ $(scontrol -o show job "$merge_job") == *" Reason=DependencyNeverSatisfied "* ]]; }
wait_for 20 never || fail "the merge job after failed tasks is not held: $(scontrol -o show job "$merge_job" |
  grep -o 'JobState=[^ ]*\|Reason=[^ ]*' | tr '\n' ' ')"
[ -z "$(find "$bad_parts" -name 'part-*')" ] || fail "a failed task left a part: $(ls "$bad_parts")"
[ ! -e "$tmp/work/bad.csv" ] || fail "a merge ran after failed tasks"
scancel "$merge_job"

say "passed: $TASKS tasks x $RUNS runs (seeds $SEED0..$((SEED0 + TASKS * RUNS - 1))) merged are" \
  "byte-identical to one process;" \
  "failed tasks leave no part and hold the merge; $((SECONDS - started)) s in all"
