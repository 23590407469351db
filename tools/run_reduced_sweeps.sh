#!/usr/bin/env bash
# Runs the reduced-scale sweeps of the paper's figures in priority order (data/sweeps/*_reduced.toml),
# each point an ensemble; finished points are skipped, so the script resumes where it stopped.
# Usage: tools/run_reduced_sweeps.sh [BINARY] [OUT_ROOT] [JOBS]
#   BINARY   intrudermd to use (default build/intrudermd)
#   OUT_ROOT where sweep directories go (default runs/sweeps); one directory per sweep name
#   JOBS     seeds run at a time, one thread each (default: the machine's cores)
# SWEEPS="name ..." in the environment runs only those sweeps, in that order.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/intrudermd}
root=${2:-runs/sweeps}
jobs=${3:-$(nproc)}
export OMP_WAIT_POLICY=passive
order=(fig3_phi010_k3 fig3_phi030_k3 fig3_phi045_k3 ts_xi fig4_mobility_k5
       wake_phi030_k3_L120 wake_phi010_k3_L120 wake_phi030_k3_L60
       fig3_phi010_k5 fig3_phi030_k5 fig3_phi045_k5)
if [[ -n ${SWEEPS:-} ]]; then read -r -a order <<< "$SWEEPS"; fi
mkdir -p "$root"
for name in "${order[@]}"; do
  sweep=data/sweeps/${name}_reduced.toml
  start=$(date +%s)
  echo "[run_reduced_sweeps] $(date -u +%FT%TZ) start $name"
  "$bin" sweep "$sweep" --threads 1 --jobs "$jobs" --cache "$root/prepared" --out "$root/${name}_reduced" --quiet
  echo "[run_reduced_sweeps] $(date -u +%FT%TZ) done $name in $(( $(date +%s) - start )) s"
done
