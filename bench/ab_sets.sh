#!/usr/bin/env bash
# A/B of two sets of scene keys on one binary: whole runs of one seed of the paper's k = 3 scene
# at its N (70 x 30 x 30; phi 0.10, 0.30, 0.465), the full model at F = 100, 2 time units from one
# prepared state, on THREADS threads, A and B alternating in every round (round 0 fills the
# cache and is not counted). The figure is the seed's production wall time per particle-step.
# Prints "phi round tag ns" lines, then the medians and A/B (> 1: B is faster).
# Usage: bench/ab_sets.sh "KEY=VALUE ..." "KEY=VALUE ..." [BINARY] [ROUNDS] [THREADS] [WORKDIR]
#   e.g. bench/ab_sets.sh "integration.skin=0.3" "integration.skin=0.4"   (a quiet machine only)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/one_seed_run.sh
A=${1:?usage: bench/ab_sets.sh SETS_A SETS_B [BINARY] [ROUNDS] [THREADS] [WORKDIR]}
B=${2:?usage: bench/ab_sets.sh SETS_A SETS_B [BINARY] [ROUNDS] [THREADS] [WORKDIR]}
bin=${3:-build/intrudermd}
rounds=${4:-4}
threads=${5:-1}
work=${6:-$(mktemp -d /tmp/imd_ab_sets.XXXXXX)}
mkdir -p "$work"
res="$work/results.txt"
: > "$res"
echo "# $("$bin" --version | head -n 1); $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
echo "# A: $A; B: $B; $threads thread(s), OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}"
for phi in ${PHIS:-0.10 0.30 0.465}; do
  for r in $(seq 0 "$rounds"); do
    for tag in A B; do
      sets=()
      for kv in ${!tag}; do sets+=(--set "$kv"); done
      v=$(one_seed_run "$bin" "$work/o-$phi-$tag-$r" "$work/cache" "$threads" "$phi" "${sets[@]}")
      [ "$r" = 0 ] && continue
      v=${v#* }  # the wall time alone
      echo "$phi $r $tag $v" | tee -a "$res"
    done
  done
done
python3 - "$res" <<'PY'
import collections, statistics, sys
d = collections.defaultdict(list)
for line in open(sys.argv[1]):
    phi, r, tag, v = line.split()
    d[(phi, tag)].append(float(v))
print("\n| phi | A median (wall ns per particle-step) | B median | A/B | rounds where B is faster |")
print("|---|---|---|---|---|")
for phi in sorted({k[0] for k in d}, key=float):
    a, b = d[(phi, "A")], d[(phi, "B")]
    wins = sum(y < x for x, y in zip(a, b))
    print(f"| {phi} | {statistics.median(a):.2f} | {statistics.median(b):.2f} | "
          f"{statistics.median(a) / statistics.median(b):.3f} | {wins} of {len(a)} |")
PY
