#!/usr/bin/env bash
# Seeds per hour for every split of the cores between seeds and threads (issue 21): an ensemble of
# SEEDS seeds of the paper's k = 3 scene (70 x 30 x 30, F as the scene's), RUN time units each, all
# from one prepared state (--init), as J jobs of T threads for every J x T <= the cores, and one job
# of one thread; the splits alternate within each round. The wait is the environment's (libgomp's
# default unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set), and the output names it.
# Usage: bench/ensemble_splits.sh [BINARY] [ROUNDS] [OUT_CSV]   (make bench-splits; a quiet machine)
# Environment: PHIS (default "010 030 045": the scenes data/scenes/paper_phi<PHI>_k3.toml), SEEDS (4),
# RUN (4). OUT_CSV (default bench/results/ensemble_splits.csv) gets one row per run, under a '#'
# line naming the binary, the load and the wait; it is written whole at the end or not at all.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/intrudermd}
rounds=${2:-3}
out=${3:-bench/results/ensemble_splits.csv}
seeds=${SEEDS:-4}
run=${RUN:-4}
cores=$(nproc)
work=$(mktemp -d /tmp/imd_splits.XXXXXX)
trap 'rm -rf "$work"' EXIT
splits="1x1"
for j in $(seq 1 "$cores"); do
  for t in $(seq 1 "$cores"); do
    [ $((j * t)) -le "$cores" ] && [ $((j * t)) -gt 1 ] && splits="$splits ${j}x$t"
  done
done
{
  echo "# $("$bin" --version | head -n 1); $cores cores, load $(cut -d' ' -f1-3 /proc/loadavg)," \
       "$(date -u +%FT%TZ), OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}, GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-unset}," \
       "$seeds seeds of $run time units"
  echo "phi,N,jobs,threads,rep,seconds,loadavg"
} > "$work/table.csv"
for phi in ${PHIS:-010 030 045}; do
  scene=data/scenes/paper_phi${phi}_k3.toml
  # The prepared state: one seed's preparation, its state at t = 0.
  "$bin" run "$scene" --seeds 1 --threads 1 --jobs 1 --cache none --quiet --out "$work/prep-$phi" \
    --set run.duration=0.0005 --set run.steady_start=0 > /dev/null
  state=$work/prep-$phi/seed_000_final.xyz
  n=$(python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['grains'])" "$work/prep-$phi/summary.json")
  for rep in $(seq 1 "$rounds"); do
    for s in $splits; do
      j=${s%x*} t=${s#*x}
      o=$work/run-$phi-$s-$rep
      t0=$(date +%s.%N)
      "$bin" run "$scene" --init "$state" --seeds "$seeds" --jobs "$j" --threads "$t" --quiet --out "$o" \
        --set run.duration="$run" --set run.steady_start=0 > /dev/null
      t1=$(date +%s.%N)
      echo "$phi,$n,$j,$t,$rep,$(python3 -c "print(f'{$t1 - $t0:.3f}')"),$(cut -d' ' -f1 /proc/loadavg)" >> "$work/table.csv"
      rm -rf "$o"
    done
  done
done
cp "$work/table.csv" "$out.tmp" && mv "$out.tmp" "$out"
# Medians and seeds per hour, against one job of one thread.
python3 - "$out" <<'PY'
import collections, csv, statistics, sys
rows = list(csv.DictReader(line for line in open(sys.argv[1]) if not line.startswith("#")))
by = collections.defaultdict(list)
for r in rows:
    by[(r["phi"], r["N"], int(r["jobs"]), int(r["threads"]))].append(float(r["seconds"]))
print("| scene | N | jobs x threads | median s | range s | speed-up over 1 x 1 |")
print("|---|---|---|---|---|---|")
for (phi, n, j, t), v in sorted(by.items()):
    one = statistics.median(by[(phi, n, 1, 1)])
    m = statistics.median(v)
    print(f"| paper_phi{phi} | {n} | {j} x {t} | {m:.2f} | {min(v):.2f}-{max(v):.2f} | {one / m:.2f} |")
PY
