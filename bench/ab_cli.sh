#!/bin/bash
# A/B of two intrudermd binaries on whole runs of fixed length from one prepared state (the
# step benchmark advances one simulation for as long as it is timed, so a faster build reaches a
# later, different state: its ratios are biased). 1 and 2 threads, A and B alternating, round 0
# warms the prepared-state cache. Two sets of cases:
# - SIZE=reduced (the default): a 30 x 15 x 15 box of the paper's scenes, phi 0.465 and 0.30 at
#   F = 1500, 0.10 at F = 100, 4 time units;
# - SIZE=paper: the paper's k = 3 scene at its own N (12007 at phi 0.10, 36070 at 0.30), at
#   F = 100 (few guarded steps) and 1000 (the guard sub-steps most steps), 2 time units.
# Prints "phi F threads round tag wall_ns_per_particle_step" lines (run.json's
# ns_per_particle_step_per_core counts core-seconds: divided by the threads) and the medians'
# ratios A/B (> 1: B is faster).
# Usage: [SIZE=paper] bench/ab_cli.sh BINARY_A BINARY_B [WORKDIR] [ROUNDS]
set -euo pipefail
A=$1 B=$2 W=${3:-$(mktemp -d)} ROUNDS=${4:-3}
DATA=$(cd "$(dirname "$0")/.." && pwd)/data/scenes
case ${SIZE:-reduced} in
  reduced)
    SCENE=$DATA/paper_phi045_k3.toml CASES="0.465:1500 0.30:1500 0.10:100"
    SETS=(--set box.lengths=[30.0,15.0,15.0] --set run.duration=4 --set run.steady_start=2) ;;
  paper)
    SCENE=$DATA/paper_phi030_k3.toml CASES="0.10:100 0.10:1000 0.30:100 0.30:1000"
    SETS=(--set run.duration=2.0 --set run.steady_start=1.0) ;;
  *) echo "ab_cli.sh: SIZE must be reduced or paper, not '$SIZE'" >&2; exit 2 ;;
esac
mkdir -p "$W"
res="$W/results.txt"
: > "$res"
for c in $CASES; do
  phi=${c%:*} F=${c#*:}
  for th in 1 2; do
    for r in $(seq 0 "$ROUNDS"); do
      for tag in A B; do
        bin=${!tag} out="$W/run"
        rm -rf "$out"
        "$bin" run "$SCENE" --threads "$th" --jobs 1 --seeds 1 --cache "$W/cache" --out "$out" --quiet \
          "${SETS[@]}" --set grains.count=0 --set grains.phi="$phi" --set drive.force="$F" \
          --set preparation.duration=10 > /dev/null
        [ "$r" = 0 ] && continue
        v=$(python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['ns_per_particle_step_per_core'] / $th)" \
              "$out/run.json")
        echo "$phi $F $th $r $tag $v" | tee -a "$res"
      done
    done
  done
done
rm -rf "$W/run"
python3 - "$res" <<'PY'
import sys, statistics, collections
d = collections.defaultdict(list)
for line in open(sys.argv[1]):
    phi, F, th, _, tag, v = line.split()
    d[(phi, F, th, tag)].append(float(v))
print("| phi | F | threads | A median | B median | A/B |\n|---|---|---|---|---|---|")
for k in sorted({k[:3] for k in d}, key=lambda k: (-float(k[0]), float(k[1]), k[2])):
    a, b = statistics.median(d[k + ("A",)]), statistics.median(d[k + ("B",)])
    print(f"| {k[0]} | {k[1]} | {k[2]} | {a:.2f} | {b:.2f} | {a / b:.3f} |")
PY
