#!/usr/bin/env bash
# Background worker for the PPO sets (Tables 36, 39): computes every missing PPO cell JSON.
# Several workers may run at once (one core each); a lock directory per cell keeps them apart.
# Usage: benchmarks/ppo_worker.sh [reverse]
set -u
cd "$(dirname "$0")/.."
cells=$(gdir cells ppo)
[ "${1:-}" = reverse ] && cells=$(echo "$cells" | tac)
mkdir -p results/.locks
for c in $cells; do
  out="results/$c.json"
  [ -f "$out" ] && continue
  lock="results/.locks/$(echo "$c" | tr / _)"
  mkdir "$lock" 2>/dev/null || continue
  [ -f "$out" ] || PYTHONWARNINGS=ignore gdir run "$c"
  rmdir "$lock"
done
