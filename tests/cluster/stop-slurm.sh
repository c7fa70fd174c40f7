#!/usr/bin/env bash
# Stop what tests/cluster/start-slurm.sh started in a state directory, and nothing else:
#
#   tests/cluster/stop-slurm.sh DIR      (or $GDIR_SLURM_DIR)
#
# cancels the jobs still in this cluster's queue, ends each daemon listed in DIR/started by its
# PID file (checking that the PID still names that program), and removes the munge directory
# start-slurm.sh made (listed there too).  The state directory itself, with slurm.conf, the logs
# and jobcomp.log, stays: it is the caller's to keep or remove.
set -uo pipefail

dir="${1:-${GDIR_SLURM_DIR:-}}"
[ -n "$dir" ] || { echo "usage: stop-slurm.sh DIR (the directory start-slurm.sh printed)" >&2; exit 2; }
[ -d "$dir" ] && [ ! -L "$dir" ] && [ -s "$dir/started" ] || { echo "stop-slurm.sh: nothing started from $dir" >&2; exit 0; }
export SLURM_CONF="$dir/slurm.conf"

if grep -q '^slurmctld ' "$dir/started" && scontrol ping >/dev/null 2>&1; then
  scancel --full --quiet --state=PENDING,RUNNING,SUSPENDED "--user=$(id -un)" 2>/dev/null || true
  for _ in $(seq 50); do [ -z "$(squeue -h -t PD,R,CG,S 2>/dev/null)" ] && break; sleep 0.2; done
fi

# Reverse order: slurmd, slurmctld, munged; then the munge directory.
tac "$dir/started" | while read -r name path; do
  if [ "$name" = munge-dir ]; then
    # Only a directory start-slurm.sh made inside this one (mktemp -d DIR/munge.XXXXXXXX).
    case "$path" in "$dir"/munge.*) [ -d "$path" ] && [ ! -L "$path" ] && rm -rf -- "$path" ;; esac
    continue
  fi
  [ -s "$path" ] || continue
  pid="$(cat "$path")"
  if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then
    kill "$pid"
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
    echo "stop-slurm.sh: stopped $name ($pid)" >&2
  fi
  rm -f -- "$path"
done
: > "$dir/started"
