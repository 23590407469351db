#!/usr/bin/env bash
# Cost per particle-step against N at fixed phi (the aim: flat within 20% from N = 1e3 to 1e6),
# and with a k = 10 intruder against k = 3 (no more than 10% dearer). The full model (mu 0.1,
# xi 1, n_kick 200, F 100) at phi = 0.30, box 70:30:30 scaled to N, one seed, short runs
# (preparation 0.5, run 1.0 time units = 2000 steps); the figure is run.json's production-phase
# ns_per_particle_step_per_core. Usage: bench/scaling.sh [BINARY] [THREADS] (default build/intrudermd, 1).
# Writes a markdown table to stdout. About 5 minutes on one core (the N = 1e6 run dominates).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/intrudermd}
threads=${2:-1}
work=$(mktemp -d /tmp/imd_scaling.XXXXXX)
trap 'rm -rf "$work"' EXIT
run() {  # N k -> ns per particle-step
  local n=$1 k=$2
  local box
  box=$(python3 -c "
import math
v = $n * math.pi / 6 / 0.30
s = (v / (70 * 30 * 30)) ** (1 / 3)
print('[%.4f, %.4f, %.4f]' % (70 * s, 30 * s, 30 * s))")
  "$bin" run data/scenes/paper_phi030_k3.toml --out "$work/n$n-k$k" --force --quiet --threads "$threads" --jobs 1 \
    --seeds 1 --set "box.lengths=$box" --set grains.count=0 --set grains.phi=0.30 --set "intruder.k=$k" \
    --set drive.force=100.0 --set preparation.duration=0.5 --set run.duration=1.0 --set run.steady_start=0.5 \
    > /dev/null 2>&1 || { echo "scaling: run N=$n k=$k failed (see $work)" >&2; trap - EXIT; exit 1; }
  python3 -c "import json; j = json.load(open('$work/n$n-k$k/run.json')); print(j['ns_per_particle_step_per_core'])"
}
echo "| N (phi 0.30) | k | ns per particle-step per core ($threads thread(s)) |"
echo "|---|---|---|"
for n in 1000 10000 100000 1000000; do echo "| $n | 3 | $(run $n 3) |"; done
for k in 3 10; do echo "| 36070 | $k | $(run 36070 $k) |"; done
