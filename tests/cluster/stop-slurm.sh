#!/usr/bin/env bash
# Stop what tests/cluster/start-slurm.sh started, and nothing else: cancel the jobs still in
# this cluster's queue, then end each daemon listed in $GDIR_SLURM_DIR/started by its PID file
# (checking the PID still names that program), and remove the /etc/slurm/slurm.conf link.
set -uo pipefail

dir="${GDIR_SLURM_DIR:-/tmp/gdir-slurm}"
[ -s "$dir/started" ] || { echo "stop-slurm.sh: nothing started from $dir"; exit 0; }

if grep -q '^slurmctld ' "$dir/started" && scontrol ping >/dev/null 2>&1; then
  scancel --full --quiet --state=PENDING,RUNNING,SUSPENDED "--user=$(id -un)" 2>/dev/null || true
  for _ in $(seq 50); do [ -z "$(squeue -h -t PD,R,CG,S 2>/dev/null)" ] && break; sleep 0.2; done
fi

# Reverse order: slurmd, slurmctld, munged.
tac "$dir/started" | while read -r name pidfile; do
  [ -s "$pidfile" ] || continue
  pid="$(cat "$pidfile")"
  if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then
    kill "$pid"
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
    echo "stop-slurm.sh: stopped $name ($pid)"
  fi
  rm -f "$pidfile"
done
: > "$dir/started"
if [ "$(readlink /etc/slurm/slurm.conf 2>/dev/null)" = "$dir/slurm.conf" ]; then rm -f /etc/slurm/slurm.conf; fi
