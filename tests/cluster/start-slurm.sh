#!/usr/bin/env bash
# A single-node SLURM on this machine, for the cluster tests (README, "Running on a cluster").
#
#   dir=$(tests/cluster/start-slurm.sh)          # a fresh state directory (mktemp -d), printed
#   tests/cluster/start-slurm.sh /path/to/dir    # or one the caller names (or $GDIR_SLURM_DIR)
#   . "$dir/env"                                 # SLURM_CONF=$dir/slurm.conf, $dir/bin first on PATH
#   tests/cluster/stop-slurm.sh "$dir"
#
# Needs root and Debian's slurm-wlm and munge (apt-get install -y slurm-wlm munge).  Everything it
# writes is inside the state directory: slurm.conf, the daemons' state, spool, logs and PID files,
# jobcomp.log (the scheduler's record of every finished job), and a directory of its own (made by
# mktemp -d) for the munged it starts, which listens on a socket there (slurm.conf's AuthInfo).
# Nothing outside is removed, replaced or linked: no /etc/slurm, no /run/munge; the clients read
# this cluster's configuration from SLURM_CONF.  The SLURM executor plugin's jobstep drops every
# SLURM_* variable (SLURM_CONF too) before the `srun` inside a job, so $dir/bin/srun, first on
# the PATH that $dir/env sets (and the jobs inherit), is a two-line wrapper that sets it again.
# A caller-named directory must be a real directory (not a link) owned by root and writable by
# nobody else, or not exist yet (it is then created); a slurm.conf already in it must be one this
# script wrote.  Every daemon it starts is
# listed in $dir/started with its PID file; stop-slurm.sh ends exactly those.  Running it twice on
# the same directory is harmless.  The directory is printed on stdout, everything else on stderr.
#
# Measured choices (/work/shared/design/cluster-notes.md): no cgroup plugins (linuxproc, task/none,
# jobacct_gather/none), cons_tres with CR_Core_Memory so 1-CPU jobs share the node, accounting
# off, so the executor plugin polls squeue (slurm-status-command: squeue), which needs MinJobAge
# >= 3 x slurm-init-seconds-before-status-checks; EnforcePartLimits=ALL rejects a job that can
# never fit at submission instead of leaving it pending forever.
set -euo pipefail

say() { echo "start-slurm.sh: $*" >&2; }
die() { say "$*"; exit 1; }
marker="# written by gdir tests/cluster/start-slurm.sh"

[ "$(id -u)" = 0 ] || die "needs root"
for bin in munged munge unmunge slurmctld slurmd scontrol sinfo; do
  command -v "$bin" >/dev/null || die "$bin missing (apt-get install -y slurm-wlm munge)"
done

dir="${1:-${GDIR_SLURM_DIR:-}}"
if [ -z "$dir" ]; then
  dir="$(mktemp -d /tmp/gdir-slurm.XXXXXXXX)"
elif [ -e "$dir" ] || [ -L "$dir" ]; then
  [ -d "$dir" ] && [ ! -L "$dir" ] || die "$dir is not a directory (or is a link); refusing to use it"
  [ "$(stat -c %u "$dir")" = 0 ] || die "$dir is not owned by root; refusing to use it"
  case "$(stat -c %A "$dir")" in
    ?????w???? | ????????w?) die "$dir is writable by others; refusing to use it" ;;
  esac
else
  mkdir -m 0700 "$dir"
fi
dir="$(cd "$dir" && pwd -P)"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

if [ -s "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null && scontrol ping >/dev/null 2>&1; then
  say "already running ($dir)"
  echo "$dir"
  exit 0
fi
# What this script may write in the directory: its own files, never through a link.
for name in slurm.conf env bin started jobcomp.log slurmctld.log slurmd.log state spool; do
  [ ! -L "$dir/$name" ] || die "$dir/$name is a link; refusing to write through it"
done
if [ -e "$conf" ] && ! grep -qxF "$marker" "$conf"; then
  die "$conf exists and is not ours; refusing to replace it"
fi

host="$(hostname -s)"
cpus="$(nproc)"
mem_total="$(free -m | awk '/^Mem:/ {print $2}')"
mem=$(( mem_total * 9 / 10 ))

mkdir -p "$dir/state" "$dir/spool" "$dir/bin"
srun_bin="$(PATH="$(printf %s "$PATH" | tr : '\n' | grep -vxF "$dir/bin" | paste -sd:)" command -v srun)" \
  || die "srun missing (apt-get install -y slurm-wlm)"
printf '#!/bin/sh\n# written by gdir tests/cluster/start-slurm.sh: srun of this cluster\nSLURM_CONF=%s exec %s "$@"\n' \
  "$conf" "$srun_bin" > "$dir/bin/srun"
chmod 0755 "$dir/bin/srun"
printf 'export SLURM_CONF=%s\nexport PATH=%s/bin:"$PATH"\n' "$conf" "$dir" > "$dir/env"
: > "$dir/started"

# munged, our own: its socket, PID, log and seed in a directory made for it (traversable by the
# munge user, who owns it); slurm.conf points the daemons and clients at that socket.
chmod o+x "$dir"  # munged (user munge) reaches its directory inside this one
munge_dir="$(mktemp -d "$dir/munge.XXXXXXXX")"
chown munge:munge "$munge_dir"
chmod 0755 "$munge_dir"
socket="$munge_dir/munge.socket"
echo "munge-dir $munge_dir" >> "$dir/started"

cat > "$conf" <<CONF
$marker
ClusterName=gdir
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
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
# status needs >= 3 x its first status-check delay; the tests read job records too).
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
chmod 0644 "$conf"

runuser -u munge -- munged --force --socket="$socket" --pid-file="$munge_dir/munged.pid" \
  --log-file="$munge_dir/munged.log" --seed-file="$munge_dir/munged.seed"
for _ in $(seq 50); do [ -s "$munge_dir/munged.pid" ] && break; sleep 0.1; done
echo "munged $munge_dir/munged.pid" >> "$dir/started"
munge -S "$socket" -n | unmunge -S "$socket" >/dev/null || die "munged does not answer on $socket"

slurmctld -c -f "$conf"
for _ in $(seq 100); do [ -s "$dir/slurmctld.pid" ] && scontrol ping >/dev/null 2>&1 && break; sleep 0.1; done
echo "slurmctld $dir/slurmctld.pid" >> "$dir/started"
slurmd -f "$conf"
for _ in $(seq 100); do [ -s "$dir/slurmd.pid" ] && break; sleep 0.1; done
echo "slurmd $dir/slurmd.pid" >> "$dir/started"

for _ in $(seq 300); do
  state="$(sinfo -h -n "$host" -o %T 2>/dev/null || true)"
  if [ "$state" = idle ]; then
    say "node $host idle ($cpus CPUs, ${mem} MB); . $dir/env"
    echo "$dir"
    exit 0
  fi
  sleep 0.1
done
die "node $host not idle after 30 s (state: ${state:-?}); see $dir/slurmctld.log, $dir/slurmd.log"
