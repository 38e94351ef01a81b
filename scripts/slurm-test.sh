#!/usr/bin/env bash
# Runs a tiny campaign through a real single-node Slurm on this machine (no mock scheduler):
# installs Debian's slurm-wlm if missing, starts munged, slurmctld and slurmd on localhost with a
# throw-away slurm.conf (/work/shared/notes/slurm-single-node.md), submits the campaign with
# `densus_campaign --slurm`, waits for the job array, checks that every task completed and that
# the runner now finds every result complete (a second, local invocation starts nothing), and
# stops the daemons it started. Needs root and apt; exits 77 (CTest: skipped) without them.
#
#   scripts/slurm-test.sh [BIN_DIR]     (default: build/bin)
set -euo pipefail
BIN=$(cd "${1:-build/bin}" && pwd)

skip() { echo "slurm-test: skipped: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root (installs slurm-wlm and starts its daemons)"
command -v apt-get >/dev/null || skip "needs apt-get (Debian) to install slurm-wlm"
if [ ! -x "$BIN/densus_campaign" ] || [ ! -x "$BIN/densus_run" ]; then
  echo "slurm-test: no densus_campaign or densus_run in $BIN" >&2
  exit 1
fi
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null; then
  echo "slurm-test: installing slurm-wlm"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm >/dev/null
fi
if (exec 3<>/dev/tcp/127.0.0.1/6817) 2>/dev/null; then
  skip "port 6817 is taken (another slurmctld runs here); this test needs its own cluster"
fi

W=$(mktemp -d /tmp/densus-slurm.XXXXXX)
mkdir -p "$W"/{state,spool,log,out}
started=()  # pid files of the daemons this script started, stopped in reverse order
cleanup() {
  for ((i = ${#started[@]} - 1; i >= 0; i--)); do
    pid=$(cat "${started[i]}" 2>/dev/null) || continue
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
  rm -rf "$W"
}
trap cleanup EXIT

cat > "$W/slurm.conf" <<EOF
ClusterName=densustest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$W/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SlurmdParameters=config_overrides
MailProg=/bin/true
ReturnToService=2
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=4 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$W/slurm.conf

# munged first (a slurmd without it hangs); reuse one that already answers.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  mkdir -p /run/munge && chown munge:munge /run/munge
  runuser -u munge -- /usr/sbin/munged
  started+=(/run/munge/munged.pid)
  munge -n | unmunge >/dev/null
fi
slurmctld && started+=("$W/slurmctld.pid")
slurmd -N localhost && started+=("$W/slurmd.pid")
for _ in $(seq 150); do
  [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = idle ] && break
  sleep 0.2
done
if [ "$(sinfo -h -n localhost -o %t)" != idle ]; then
  echo "slurm-test: the node did not become idle" >&2
  cat "$W"/log/*.log >&2
  exit 1
fi

cat > "$W/slurm_tiny.toml" <<'EOF'
# A tiny campaign for the Slurm test: 3 points, 50 grains, strain 0.05.
[defaults]
n_grains = 50
band_margin = 2
strain = 0.05
sample_strain = 0.01
[tiers.tiny]
[[grids]]
I_over_J = [0, 10, 100]
inertial_number = 0.1
EOF
run() { "$BIN/densus_campaign" "$W/slurm_tiny.toml" --tier tiny --results "$W/results" "$@"; }
out=$(run --slurm)
echo "$out"
jid=$(sed -n 's/.*job array \([0-9][0-9]*\).*/\1/p' <<<"$out")
[ -n "$jid" ] || { echo "slurm-test: no job id from densus_campaign --slurm" >&2; exit 1; }
for _ in $(seq 1500); do [ -z "$(squeue -h -j "$jid" 2>/dev/null)" ] && break; sleep 0.2; done
if [ -n "$(squeue -h -j "$jid" 2>/dev/null)" ]; then
  echo "slurm-test: job $jid still queued after 300 s" >&2
  exit 1
fi

fail=0
done_tasks=$(grep "ArrayJobId=$jid " "$W/log/jobcomp.txt" | grep -c JobState=COMPLETED || true)
[ "$done_tasks" -eq 3 ] || { echo "slurm-test: $done_tasks of 3 tasks COMPLETED" >&2; fail=1; }
n_results=$(find "$W/results/slurm_tiny/tiny" -name '????????????????.h5' | wc -l)
[ "$n_results" -eq 3 ] || { echo "slurm-test: $n_results of 3 result files" >&2; fail=1; }
grep -c submitted "$W/results/slurm_tiny/tiny/manifest.tsv" >/dev/null || fail=1
# The runner itself checks each result (complete = 1, parameters match): all must be skipped.
again=$(run --jobs 1)
if grep -q '^start ' <<<"$again" || [ "$(grep -c '^skipped ' <<<"$again")" -ne 3 ]; then
  echo "slurm-test: a local run after the array did not skip every point:" >&2
  echo "$again" >&2
  fail=1
fi
if [ "$fail" -ne 0 ]; then
  cat "$W"/results/slurm/*.out "$W"/log/slurmctld.log >&2 || true
  exit 1
fi
echo "slurm-test: ok (job $jid: 3 tasks completed, 3 results, all reused by a local run)"
