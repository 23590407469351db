# Sourced by the whole-run benchmarks (bench/wait_policy.sh, bench/ab_sets.sh): one seed of the
# paper's k = 3 scene, the full model at F = 100, 2 time units from the prepared state in CACHE.
# one_seed_run BINARY OUT CACHE THREADS PHI [--set KEY=VALUE ...]: runs it into OUT (replaced),
# prints "grains wall_ns_per_particle_step" and removes OUT; exits the script on a failed run.
# run.json's ns_per_particle_step_per_core counts core-seconds, hence the division by THREADS.
one_seed_run() {
  local bin=$1 out=$2 cache=$3 threads=$4 phi=$5
  shift 5
  rm -rf "$out"
  "$bin" run data/scenes/paper_phi030_k3.toml --threads "$threads" --jobs 1 --seeds 1 --cache "$cache" \
    --out "$out" --quiet --set grains.count=0 --set grains.phi="$phi" --set drive.force=100.0 \
    --set preparation.duration=10.0 --set run.duration=2.0 --set run.steady_start=1.0 "$@" > /dev/null ||
    { echo "one_seed_run: run $out failed" >&2; exit 1; }
  python3 -c "import json, sys; d = sys.argv[1] + '/'
print(json.load(open(d + 'summary.json'))['grains'], json.load(open(d + 'run.json'))['ns_per_particle_step_per_core'] / $threads)" "$out"
  rm -rf "$out"
}
