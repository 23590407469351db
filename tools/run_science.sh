#!/usr/bin/env bash
# Runs the sweeps of issue 18 that need no new observables (run 4: the guard against a smaller
# step; run 2: the crossover in the long box at four densities) from a binary built at one pinned
# commit, so that later changes to scene keys, defaults or output formats cannot break their
# resume or reuse stale prepared states. Resumable: run it again and finished seeds and points are
# skipped. Each point's small results (summary.json, ensemble.csv, seeds.csv, run.json,
# scene.toml, and the merged structure and cloud tables where recorded) are copied to data/results/<sweep>/<point>/ and committed as soon as the point is
# complete; a finished sweep's sweep.csv likewise.
# Usage: tools/run_science.sh            (environment: PIN, ROOT, JOBS, NICE, SWEEPS, KEEP, COMMIT=0)
# KEEP: per-seed file globs also copied, e.g. KEEP='seed_[0-9][0-9][0-9].csv seed_*_field.csv'.
set -euo pipefail
cd "$(dirname "$0")/.."
pin=${PIN:-20d7092}
root=${ROOT:-runs/science}
jobs=${JOBS:-$(nproc)}
order=(${SWEEPS:-dtcheck_phi010_k3_L60_dt0005 dtcheck_phi010_k3_L60_dt00025
       crossover_phi020_k3_L120_low crossover_phi020_k3_L120_high
       crossover_phi040_k3_L120_low crossover_phi040_k3_L120_high
       crossover_phi010_k3_L120_low})
log() { echo "[run_science] $(date -u +%FT%TZ) $*"; }

bin=$root/bin/intrudermd-$pin
if [ ! -x "$bin" ]; then
  src=$root/src-$pin
  [ -d "$src" ] || git worktree add --detach "$src" "$pin"
  make -C "$src" build > "$root/build-$pin.log" 2>&1 || { log "build of $pin failed: $root/build-$pin.log"; exit 1; }
  mkdir -p "$root/bin"
  cp "$src/build/intrudermd" "$bin.tmp" && mv "$bin.tmp" "$bin"
fi
log "binary $bin ($("$bin" --version | head -n 1))"

# Copies every complete point of sweep $1 (run directory $2) not yet copied and commits it.
collect() {
  local name=$1 dir=$2 p dest new=()
  for p in "$dir"/*/; do
    p=${p%/}
    [ -f "$p/summary.json" ] || continue
    dest=data/results/$name/$(basename "$p")
    [ -f "$dest/summary.json" ] && continue
    mkdir -p "$dest"
    for f in scene.toml run.json seeds.csv ensemble.csv summary.json; do cp "$p/$f" "$dest/$f"; done
    # The merged structure and cloud tables, where the scene records them (small, as the rest).
    for f in msd_ensemble.csv crystal_ensemble.csv ensemble_cloud.csv; do
      [ -f "$p/$f" ] && cp "$p/$f" "$dest/$f"
    done
    # Per-seed files the sweep's analysis needs (KEEP: globs, e.g. the series and field files).
    local g
    for g in ${KEEP:-}; do
      for f in "$p"/$g; do [ -f "$f" ] && cp "$f" "$dest/"; done
    done
    new+=("$dest")
  done
  if [ -f "$dir/sweep.csv" ] && ! cmp -s "$dir/sweep.csv" "data/results/$name/sweep.csv"; then
    cp "$dir/sweep.csv" "data/results/$name/sweep.csv"
    new+=("data/results/$name/sweep.csv")
  fi
  [ ${#new[@]} -gt 0 ] || return 0
  log "$name: ${new[*]}"
  [ "${COMMIT:-1}" = 1 ] || return 0
  # Another git process (a merge, a commit) may hold the index: retry for a while.
  local try
  for try in $(seq 1 30); do
    if git add -- "${new[@]}" 2>/dev/null &&
       git commit -q -m "Results: $name, ${#new[@]} new (pinned binary $pin)" -- "${new[@]}" 2>/dev/null; then
      return 0
    fi
    sleep 20
  done
  log "$name: could not commit ${new[*]}; copied only"
}

export OMP_WAIT_POLICY=passive
for name in "${order[@]}"; do
  dir=$root/$name
  log "start $name"
  nice -n "${NICE:-19}" "$bin" sweep "data/sweeps/$name.toml" --threads 1 --jobs "$jobs" \
      --cache "$root/prepared" --out "$dir" --quiet > "$root/$name.log" 2>&1 &
  pid=$!
  while kill -0 "$pid" 2> /dev/null; do
    sleep 60
    collect "$name" "$dir"
  done
  rc=0; wait "$pid" || rc=$?
  collect "$name" "$dir"
  [ $rc -eq 0 ] || { log "$name exited $rc: $root/$name.log"; exit $rc; }
  log "done $name"
done
log "all done"
