#!/usr/bin/env bash
# The regions of a step timed thread by thread (bench/probes/omp_region_times.cpp) at the paper's
# three N for k = 3, on 1 and 2 threads under libgomp's default wait (or the environment's), and the
# per-phase model drawn from them (tools/region_model.py): where the time of a 2-thread step goes.
# Usage: bench/probe_regions.sh BUILD_DIR [STEPS] [OUT_DIR] [ROUNDS]   (make probe-regions)
# Writes OUT_DIR/omp_region_times.tsv (under a '#' line naming the commit, the load and the wait;
# a column `round`: the probe runs ROUNDS times, default 5, each round every N and model on 1 and 2
# threads, since this machine's speed drifts by tens of percent between runs) and
# OUT_DIR/omp_region_model.md (medians over the rounds), each complete or not at all. Regions
# opened by functions of internal linkage are named through addr2line. Means something only on a
# quiet machine.
set -euo pipefail
build=${1:?usage: bench/probe_regions.sh BUILD_DIR [STEPS] [OUT_DIR]}
steps=${2:-1000}
out=${3:-bench/results}
rounds=${4:-5}
probe=$build/bench/probe_omp_region_times
[ -x "$probe" ] || { echo "probe_regions: no $probe (make probe-regions builds it)" >&2; exit 2; }
mkdir -p "$out"
tmp=$(mktemp "$out/.omp_region_times.XXXXXX")
trap 'rm -f "$tmp"' EXIT
{
  echo "# commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(nproc) cores," \
       "load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%Y-%m-%dT%H:%M:%SZ)," \
       "OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}, GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-unset}, $steps steps"
  first=1
  for round in $(seq 1 "$rounds"); do
    for n in 12007 36070 55960; do
      # The header once; each N's prepared-state line (on stderr) stays out of the table.
      "$probe" --n "$n" --steps "$steps" | awk -v r="$round" -v first=$first -F'\t' \
          'NR == 1 { if (first) print "round\t" $0; next } { print r "\t" $0 }'
      first=0
    done
  done
} > "$tmp"
# local@0x...: a region of a function with internal linkage; addr2line names it.
for addr in $(grep -o 'local@0x[0-9a-f]*' "$tmp" | sort -u | cut -d@ -f2); do
  name=$(addr2line -f -C -e "$probe" "$addr" | head -n 1 |
         sed -e 's/(anonymous namespace):://g' -e 's/, /,/g' -e 's/(.*//' -e 's/.* //' -e 's/^imd:://')
  sed -i "s/local@$addr/${name:-local}@$addr/" "$tmp"
done
chmod 644 "$tmp"
mv "$tmp" "$out/omp_region_times.tsv"
trap - EXIT
echo "probe_regions: $out/omp_region_times.tsv"
python3 "$(dirname "$0")/../tools/region_model.py" "$out/omp_region_times.tsv" "$out/omp_region_model.md"
