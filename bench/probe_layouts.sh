#!/usr/bin/env bash
# The storage-layout probes of issue 21 (bench/probes/): the drift's pass on plain arrays and the
# engine's drift and kicks, each in one thread, two threads over shared arrays, two threads over
# arrays of their own and two processes; and the regions and barriers a step opens (counted).
# Usage: bench/probe_layouts.sh BUILD_DIR [PASSES] [OUT_DIR]  (make probe-layouts)
# Each table goes to OUT_DIR (default bench/results) under a '#' line naming the commit, the
# machine and its load; a table is written to a temporary file and moved into place when complete.
# The timings mean something only on a quiet machine (nothing else running, load < 0.5).
set -euo pipefail
build=${1:?usage: bench/probe_layouts.sh BUILD_DIR [PASSES] [OUT_DIR]}
passes=${2:-3000}
out=${3:-bench/results}
mkdir -p "$out"
stamp() {
  echo "# commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(nproc) cores," \
       "load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%Y-%m-%dT%H:%M:%SZ)," \
       "OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}"
}
run() {  # run NAME COMMAND...: COMMAND's table into OUT/NAME.tsv
  local name=$1 tmp
  shift
  tmp=$(mktemp "$out/.$name.XXXXXX")
  { stamp; "$@"; } > "$tmp" || { rm -f "$tmp"; echo "probe_layouts: $name failed" >&2; exit 1; }
  chmod 644 "$tmp"
  mv "$tmp" "$out/$name.tsv"
  echo "probe_layouts: $out/$name.tsv"
  cat "$out/$name.tsv"
}
# The layouts are two threads by construction, with a parallel region per pass; a thread that
# sleeps between passes (passive) streams its half slower than one that spins (active), so the
# plain-array probe runs both ways (bench/RESULTS.md, "Waiting at barriers").
OMP_WAIT_POLICY=active run layouts_l2_halves_active "$build/bench/probe_l2_halves" --passes "$passes"
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
run layouts_l2_halves "$build/bench/probe_l2_halves" --passes "$passes"
run layouts_engine "$build/bench/probe_layouts_engine" --passes "$passes"
run omp_sync_count "$build/bench/probe_omp_sync_count" --steps "${SYNC_STEPS:-1000}"
