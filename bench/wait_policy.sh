#!/usr/bin/env bash
# One seed on 1 and 2 threads under OpenMP's two ways of waiting at a barrier: libgomp's default
# (spin for a while, then sleep) and OMP_WAIT_POLICY=passive (sleep at once). Whole runs at the
# paper's N (70 x 30 x 30, k = 3; phi 0.10, 0.30, 0.465) and in smaller boxes at phi 0.10, the
# full model at F = 100 from one prepared state, the four configurations alternating in every
# round (round 0 fills the cache and is not counted). The figure is the seed's production wall
# time per particle-step (run.json's ns_per_particle_step_per_core counts core-seconds: divided
# by the threads). Prints "N phi policy threads round ns" lines, then the medians and speed-ups.
# Usage: bench/wait_policy.sh [BINARY] [ROUNDS] [WORKDIR]   (make bench-wait; a quiet machine only)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/one_seed_run.sh
bin=${1:-build/intrudermd}
rounds=${2:-3}
work=${3:-$(mktemp -d /tmp/imd_wait.XXXXXX)}
mkdir -p "$work"
res="$work/results.txt"
: > "$res"
echo "# $("$bin" --version | head -n 1); $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
# phi:box (the box's edges, x:y:z)
cases=${CASES:-0.10:30:15:15 0.10:50:20:20 0.10:70:30:30 0.30:70:30:30 0.465:70:30:30}
for c in $cases; do
  IFS=: read -r phi lx ly lz <<< "$c"
  for r in $(seq 0 "$rounds"); do
    for policy in default passive; do
      for th in 1 2; do
        if [ "$policy" = passive ]; then export OMP_WAIT_POLICY=passive; else unset OMP_WAIT_POLICY GOMP_SPINCOUNT; fi
        v=$(one_seed_run "$bin" "$work/o-$c-$policy-$th-$r" "$work/cache" "$th" "$phi" \
          --set "box.lengths=[$lx.0, $ly.0, $lz.0]")
        [ "$r" = 0 ] && continue
        echo "$phi $policy $th $r $v" | tee -a "$res"
      done
    done
  done
done
python3 - "$res" <<'PY'
import collections, statistics, sys
d = collections.defaultdict(list)
for line in open(sys.argv[1]):
    phi, policy, th, r, n, v = line.split()
    d[(int(n), phi, policy, th)].append(float(v))
print("\n| N | phi | wait | 1 thread (wall ns per particle-step) | 2 threads | speed-up of 2 threads | rounds |")
print("|---|---|---|---|---|---|---|")
for n, phi in sorted({k[:2] for k in d}):
    for policy in ("default", "passive"):
        one, two = statistics.median(d[(n, phi, policy, "1")]), statistics.median(d[(n, phi, policy, "2")])
        print(f"| {n} | {phi} | {policy} | {one:.2f} | {two:.2f} | {one / two:.2f} | {len(d[(n, phi, policy, '2')])} |")
PY
