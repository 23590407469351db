#!/usr/bin/env bash
# Runs the sweeps of the paper's figures in priority order, each point an ensemble; finished points
# are skipped, so the script resumes where it stopped.
#   SET=reduced (default): data/sweeps/*_reduced.toml, the set data/results/REPORT.md is built from
#                          (box 30 x 15 x 15 for Fig. 3, 8 seeds, 100 time units; about 3 hours
#                          on 2 quiet cores, most of it Fig. 3 at phi = 0.465)
#   SET=quick:             data/sweeps/*_quick.toml, the two-hour set (box 60 x 15 x 15 for Fig. 3,
#                          4 seeds, 40-60 time units; Fig. 4 8 seeds): 78 minutes here; its
#                          results go to data/results/quick/ (make results-quick)
# Usage: tools/run_reduced_sweeps.sh [BINARY] [OUT_ROOT] [JOBS]
#   BINARY   intrudermd to use (default build/intrudermd)
#   OUT_ROOT where sweep directories go (default runs/sweeps, runs/quick for SET=quick); one
#            directory per sweep name, and the prepared t = 0 states in OUT_ROOT/prepared
#   JOBS     seeds run at a time, one thread each (default: the machine's cores)
# SWEEPS="name ..." in the environment runs only those sweeps, in that order.
set -euo pipefail
cd "$(dirname "$0")/.."
set=${SET:-reduced}
bin=${1:-build/intrudermd}
root=${2:-runs/$([ "$set" = quick ] && echo quick || echo sweeps)}
jobs=${3:-$(nproc)}
export OMP_WAIT_POLICY=passive
case $set in
  reduced) order=(fig3_phi010_k3 fig3_phi030_k3 fig3_phi045_k3 ts_xi fig4_mobility_k5
       wake_phi030_k3_L120 wake_phi010_k3_L120 wake_phi030_k3_L60
       fig3_phi010_k5 fig3_phi030_k5 fig3_phi045_k5) ;;
  quick) order=(fig3_phi010_k3 fig3_phi030_k3 fig3_phi045_k3 fig4_mobility_k5 ts_xi
                fig3_phi010_k5 fig3_phi030_k5 fig3_phi045_k5) ;;
  *) echo "run_reduced_sweeps: SET=$set: allowed values are reduced, quick" >&2; exit 2 ;;
esac
if [[ -n ${SWEEPS:-} ]]; then read -r -a order <<< "$SWEEPS"; fi
mkdir -p "$root"
first=$(date +%s)
for name in "${order[@]}"; do
  sweep=data/sweeps/${name}_${set}.toml
  start=$(date +%s)
  echo "[run_reduced_sweeps] $(date -u +%FT%TZ) start $name"
  "$bin" sweep "$sweep" --threads 1 --jobs "$jobs" --cache "$root/prepared" --out "$root/${name}_${set}" --quiet
  echo "[run_reduced_sweeps] $(date -u +%FT%TZ) done $name in $(( $(date +%s) - start )) s"
done
echo "[run_reduced_sweeps] $(date -u +%FT%TZ) all done in $(( $(date +%s) - first )) s"
