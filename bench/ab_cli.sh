#!/bin/bash
# A/B of two intrudermd binaries on whole runs of fixed length from one prepared state (the
# step benchmark advances one simulation for as long as it is timed, so a faster build reaches a
# later, different state: its ratios are biased). Reduced box of the paper's scenes, phi 0.465 /
# 0.30 (F = 1500) and 0.10 (F = 100), 1 and 2 threads, A and B alternating, round 0 warms the
# prepared-state cache. Prints "phi threads round tag ns_per_particle_step_per_core" lines and
# the medians' ratios A/B (> 1: B is faster).
# Usage: bench/ab_cli.sh BINARY_A BINARY_B [WORKDIR] [ROUNDS]
set -euo pipefail
A=$1 B=$2 W=${3:-$(mktemp -d)} ROUNDS=${4:-3}
SCENE=$(cd "$(dirname "$0")/.." && pwd)/data/scenes/paper_phi045_k3.toml
mkdir -p "$W"
res="$W/results.txt"
: > "$res"
for phi in 0.465 0.30 0.10; do
  F=1500; [ "$phi" = 0.10 ] && F=100
  for th in 1 2; do
    for r in $(seq 0 "$ROUNDS"); do
      for tag in A B; do
        bin=${!tag}; out="$W/o-$phi-$th-$r-$tag"; rm -rf "$out"
        "$bin" run "$SCENE" --threads "$th" --jobs 1 --seeds 1 --cache "$W/cache" --out "$out" --quiet \
          --set box.lengths=[30.0,15.0,15.0] --set grains.count=0 --set grains.phi=$phi --set drive.force=$F \
          --set preparation.duration=10 --set run.duration=4 --set run.steady_start=2 >/dev/null
        [ "$r" = 0 ] && continue
        v=$(grep -o '"ns_per_particle_step_per_core": *[0-9.e+-]*' "$out/run.json" | awk -F: '{print $2}')
        echo "$phi $th $r $tag $v" | tee -a "$res"
      done
    done
  done
done
python3 - "$res" <<'PY'
import sys, statistics, collections
d = collections.defaultdict(list)
for line in open(sys.argv[1]):
    phi, th, r, tag, v = line.split()
    d[(phi, th, tag)].append(float(v))
print("| phi | threads | A median | B median | A/B |\n|---|---|---|---|---|")
for phi, th in sorted({(k[0], k[1]) for k in d}, reverse=True):
    a, b = statistics.median(d[(phi, th, "A")]), statistics.median(d[(phi, th, "B")])
    print(f"| {phi} | {th} | {a:.2f} | {b:.2f} | {a / b:.3f} |")
PY
