#!/usr/bin/env bash
# A single-node SLURM on this machine, for the cluster test (README, "Running on a cluster").
#
# Needs root and Debian's slurm-wlm and munge (apt-get install -y slurm-wlm munge).  Writes
# $GDIR_SLURM_DIR/slurm.conf (default /tmp/gdir-slurm) and links /etc/slurm/slurm.conf to it,
# starts munged (unless one answers already), slurmctld and slurmd, and waits until the node is
# idle.  Every daemon it starts writes a PID file listed in $GDIR_SLURM_DIR/started;
# tests/cluster/stop-slurm.sh ends exactly those.  Running it twice is harmless.
#
# Measured choices (/work/shared/design/cluster-notes.md): no cgroup plugins (linuxproc, task/none,
# jobacct_gather/none), cons_tres with CR_Core_Memory so 1-CPU jobs share the node, accounting
# off, so the executor plugin polls squeue (slurm-status-command: squeue), which needs MinJobAge
# >= 3 x slurm-init-seconds-before-status-checks; EnforcePartLimits=ALL rejects a job that can
# never fit at submission instead of leaving it pending forever.  Job completion records go to
# $GDIR_SLURM_DIR/jobcomp.log (jobcomp/filetxt): the scheduler's own history, no database.
set -euo pipefail

dir="${GDIR_SLURM_DIR:-/tmp/gdir-slurm}"
conf=/etc/slurm/slurm.conf
marker="# written by gdir tests/cluster/start-slurm.sh"

[ "$(id -u)" = 0 ] || { echo "start-slurm.sh: needs root" >&2; exit 1; }
for bin in munged munge slurmctld slurmd scontrol sinfo; do
  command -v "$bin" >/dev/null || { echo "start-slurm.sh: $bin missing (apt-get install -y slurm-wlm munge)" >&2; exit 1; }
done

if [ -s "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null && scontrol ping >/dev/null 2>&1; then
  echo "start-slurm.sh: already running ($dir)"
  exit 0
fi

if [ -e "$conf" ] && ! grep -qF "$marker" "$conf"; then
  echo "start-slurm.sh: $conf exists and is not ours; refusing to replace it" >&2
  exit 1
fi

host="$(hostname -s)"
cpus="$(nproc)"
mem_total="$(free -m | awk '/^Mem:/ {print $2}')"
mem=$(( mem_total * 9 / 10 ))

rm -rf "$dir/state" "$dir/spool"
mkdir -p "$dir/state" "$dir/spool"
: > "$dir/started"

cat > "$dir/slurm.conf" <<CONF
$marker
ClusterName=gdir
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CryptoType=crypto/munge
MpiDefault=none
SwitchType=switch/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
EnforcePartLimits=ALL
ReturnToService=2
# Finished jobs stay visible to squeue / scontrol show job for 10 minutes (the plugin's squeue
# status needs >= 3 x its first status-check delay; the test reads job records too).
MinJobAge=600
KillWait=5
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p /etc/slurm
ln -sfn "$dir/slurm.conf" "$conf"

# munged: reuse one that answers (not ours to stop), else start our own.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  install -d -o munge -g munge -m 0755 /run/munge
  runuser -u munge -- munged --force --pid-file=/run/munge/gdir-munged.pid
  for _ in $(seq 50); do [ -s /run/munge/gdir-munged.pid ] && break; sleep 0.1; done
  echo "munged /run/munge/gdir-munged.pid" >> "$dir/started"
  munge -n | unmunge >/dev/null
fi

slurmctld -c
for _ in $(seq 100); do [ -s "$dir/slurmctld.pid" ] && scontrol ping >/dev/null 2>&1 && break; sleep 0.1; done
echo "slurmctld $dir/slurmctld.pid" >> "$dir/started"
slurmd
for _ in $(seq 100); do [ -s "$dir/slurmd.pid" ] && break; sleep 0.1; done
echo "slurmd $dir/slurmd.pid" >> "$dir/started"

for _ in $(seq 300); do
  state="$(sinfo -h -n "$host" -o %T 2>/dev/null || true)"
  [ "$state" = idle ] && { echo "start-slurm.sh: node $host idle ($cpus CPUs, ${mem} MB; $dir)"; exit 0; }
  sleep 0.1
done
echo "start-slurm.sh: node $host not idle after 30 s (state: ${state:-?}); see $dir/slurmctld.log, $dir/slurmd.log" >&2
exit 1
