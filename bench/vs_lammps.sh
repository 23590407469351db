#!/usr/bin/env bash
# IntruderMD against LAMMPS on the same system: `make bench-lammps`.
#
# 1. Elastic (the like-for-like comparison): the core-shell potential V = 10((1.1-r)/(r-1))^2,
#    mu = 0, no noise, no intruder, box 70 x 30 x 30, the paper's N = 12007, 36070, 55960
#    (phi = 0.10, 0.30, 0.465: the paper's "0.45"), dt = 0.0005, skin 0.3. The same t = 0 state
#    (prepared by IntruderMD) is run by both codes: LAMMPS as `pair_style table linear` from a fine
#    table (lammps/make_table.py), IntruderMD through --init (no preparation).
# 2. Frictional (a PROXY, not the same model): the cost of a frictional DEM step. Ours: the full
#    model (mu = 0.1, xi = 1, n_kick = 200, intruder k = 3, F = 100). LAMMPS: gran/hooke/history
#    with friction 0.1 and rotation (nve/sphere), contact diameter 1.1, grains of the same state.
#
# Both codes on 1 and 2 cores: ours with OpenMP threads (--threads T --jobs 1), LAMMPS serial and
# `mpirun -np 2 --bind-to core` (Debian's lammps has no OPENMP package, so MPI ranks). Runs of
# the two codes alternate (ours, LAMMPS, ours, LAMMPS, ...) and the median of REPS is reported,
# because the machine is shared. The table goes to stdout and to bench/RESULTS_lammps.md.
#
# The machine is shared: before each pair of runs the script waits (up to GATE_MAX seconds) until
# other processes use at most GATE_BUSY cores, and it records how many cores others used during
# each run (from /proc/stat minus the run's own CPU time), reported as "others' cores".
#
# Environment: INTRUDERMD (binary, default build/intrudermd), REPS (default 5), WORK (scratch
# directory, default a fresh one in /tmp, removed at the end unless KEEP=1), RESULTS (output file),
# GATE_MAX (default 10 s per pair), GATE_BUDGET (default 150 s in all), GATE_BUSY (default 0.3
# cores), QUICK=1 (400-step smoke test),
# OURS_SETS (extra options for IntruderMD's timed runs, e.g. "--set integration.guard=0").
# Ours' 2-thread runs are pinned like LAMMPS's ranks (OMP_PLACES=cores OMP_PROC_BIND=close)
# unless OMP_PROC_BIND is set; other OMP_* variables pass through untouched.
set -euo pipefail
[ -n "${INTRUDERMD:-}" ] && INTRUDERMD=$(realpath -m "$INTRUDERMD")   # relative to the caller
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
IMD=${INTRUDERMD:-$ROOT/build/intrudermd}
REPS=${REPS:-5}
GATE_MAX=${GATE_MAX:-10}
GATE_BUDGET=${GATE_BUDGET:-150}   # total seconds of waiting allowed over the whole script
GATE_BUSY=${GATE_BUSY:-0.3}
RESULTS=${RESULTS:-$ROOT/bench/RESULTS_lammps.md}
LDIR=$ROOT/bench/lammps
PY=python3

# Elastic: steps per run for phi = 0.10, 0.30, 0.465 (about the same wall time per run).
declare -A STEPS_EL=([010]=6000 [030]=3000 [045]=2000)
# Frictional proxy.
STEPS_FR=2000
if [ "${QUICK:-0}" = 1 ]; then STEPS_EL=([010]=400 [030]=400 [045]=400); STEPS_FR=400; fi  # smoke test
FR_PHIS=(045 030)
DT=0.0005
PREP_DURATION=1.0          # elastic preparation of the common state (2000 steps)
NTABLE=20000               # table points (evenly spaced in r^2)
TABLE_RLO=1.002            # table's inner end: V(1.002) = 24010 u; closest pairs seen ~1.04
KN=5000                    # proxy: Hookean stiffness (matches our V at overlaps 0.03-0.05)
GAMMAN=6.4                 # proxy: normal damping, restitution 0.90 = ours at mu = 0.1
XMU=0.1                    # proxy: friction coefficient
declare -A PHI_LABEL=([010]="0.10" [030]="0.30" [045]="0.465 (paper's 0.45)")

# --- Dependencies -----------------------------------------------------------------------------
need=()
command -v lmp >/dev/null 2>&1 || need+=(lammps)
command -v mpirun >/dev/null 2>&1 || need+=(openmpi-bin)
command -v $PY >/dev/null 2>&1 || need+=(python3)
[ -x /usr/bin/time ] || need+=(time)
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    echo "vs_lammps: installing ${need[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -qq "${need[@]}" >&2 || { apt-get update -qq && apt-get install -y -qq "${need[@]}" >&2; }
  else
    echo "vs_lammps: missing packages; run: sudo apt-get install -y ${need[*]}" >&2
    exit 1
  fi
fi
[ -x "$IMD" ] || { echo "vs_lammps: $IMD not found (make build, or set INTRUDERMD)" >&2; exit 1; }
LMP=$(command -v lmp)
MPIRUN=(mpirun -np 2 --bind-to core)
[ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
[ "$(nproc)" -lt 2 ] && MPIRUN+=(--oversubscribe)

WORK=${WORK:-$(mktemp -d /tmp/vs_lammps.XXXXXX)}
mkdir -p "$WORK"
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$WORK"' EXIT
RAW=$WORK/raw.tsv
printf 'model\tphi\tN\tcores\tcode\trep\tns\tneighs\tbuilds\tcpu\tdE\tothers\n' > "$RAW"
log() { echo "[vs_lammps $(date +%T)] $*" >&2; }
NCPU=$(nproc)
HZ=$(getconf CLK_TCK)
# Busy and total jiffies of all CPUs (first line of /proc/stat).
jiffies() { awk 'NR==1 {print $2+$3+$4+$7+$8+$9, $2+$3+$4+$5+$6+$7+$8+$9}' /proc/stat; }
# Waits until others use at most GATE_BUSY cores (over 0.5 s), or GATE_MAX seconds have passed.
GATE_WAITED=0
quiet_gate() {
  local t0=$SECONDS b1 t1 b2 t2 busy
  while [ $((GATE_WAITED + SECONDS - t0)) -lt "$GATE_BUDGET" ]; do
    read -r b1 t1 < <(jiffies); sleep 0.5; read -r b2 t2 < <(jiffies)
    busy=$(awk -v b=$((b2 - b1)) -v t=$((t2 - t1)) -v n="$NCPU" 'BEGIN {printf "%.2f", (t > 0 ? b / t * n : 0)}')
    awk -v b="$busy" -v m="$GATE_BUSY" 'BEGIN {exit !(b <= m)}' && break
    if [ $((SECONDS - t0)) -ge "$GATE_MAX" ]; then
      log "machine busy ($busy cores used by others); running anyway"; break
    fi
    sleep 1
  done
  GATE_WAITED=$((GATE_WAITED + SECONDS - t0))
}
# timed OUTFILE CMD...: runs CMD (stdout+stderr to OUTFILE); sets OTHERS = cores used by other
# processes during the run (busy CPU time from /proc/stat minus the command's own, over wall).
timed() {
  local out=$1 b1 t1 b2 t2 rc=0; shift
  read -r b1 t1 < <(jiffies)
  /usr/bin/time -f "%e %U %S" -o "$out.time" "$@" > "$out" 2>&1 || rc=$?
  read -r b2 t2 < <(jiffies)
  OTHERS=$(awk -v b=$((b2 - b1)) -v hz="$HZ" -v n="$NCPU" '{o = (b / hz - $2 - $3) / ($1 > 0 ? $1 : 1);
    if (o < 0) o = 0; if (o > n) o = n; printf "%.2f", o}' "$out.time" 2>/dev/null || echo nan)
  return $rc
}

scene() { echo "$ROOT/data/scenes/paper_phi$1_k3.toml"; }
ELASTIC_SETS=(--set intruder.k=0 --set drive.mu=0 --set drive.xi=0 --set drive.force=0)
FRICTION_SETS=(--set drive.force=100 --set drive.mu=0.1 --set drive.xi=1 --set drive.n_kick=200 --set intruder.k=3)
COMMON=(--seeds 1 --jobs 1 --cache none --quiet --set output.field_radius=0 --set seeds.base=1)
read -r -a OURS_EXTRA <<< "${OURS_SETS:-}"

# --- Common initial states (IntruderMD, seed 1, one thread) -----------------------------------
$PY "$LDIR/make_table.py" "$WORK/coreshell.table" $NTABLE $TABLE_RLO
for p in 010 030 045; do
  log "preparing the elastic state, phi ${PHI_LABEL[$p]}"
  "$IMD" run "$(scene $p)" "${ELASTIC_SETS[@]}" "${COMMON[@]}" --threads 1 \
    --set preparation.duration=$PREP_DURATION --set run.duration=0 --set run.steady_start=0 \
    --out "$WORK/prep_el_$p" --force > "$WORK/prep_el_$p.log" 2>&1 || { tail -5 "$WORK/prep_el_$p.log" >&2; exit 1; }
  $PY "$LDIR/xyz2data.py" "$WORK/prep_el_$p/seed_000_final.xyz" "$WORK/el_$p.data" atomic
done
for p in "${FR_PHIS[@]}"; do
  log "preparing the frictional state, phi ${PHI_LABEL[$p]} (elastic preparation, then 1000 steps of the full model)"
  "$IMD" run "$(scene $p)" "${FRICTION_SETS[@]}" "${COMMON[@]}" --threads 1 \
    --set preparation.duration=$PREP_DURATION --set run.duration=0.5 --set run.steady_start=0.5 \
    --set output.series_interval=0.5 --out "$WORK/prep_fr_$p" --force > "$WORK/prep_fr_$p.log" 2>&1 \
    || { tail -5 "$WORK/prep_fr_$p.log" >&2; exit 1; }
  $PY "$LDIR/xyz2data.py" "$WORK/prep_fr_$p/seed_000_final.xyz" "$WORK/fr_$p.data" sphere 1.1
done

# --- One run of each code ---------------------------------------------------------------------
# run_ours MODEL PHI CORES REP STEPS -> appends a row to RAW
run_ours() {
  local model=$1 p=$2 cores=$3 rep=$4 steps=$5 dir sets state n
  local dur int
  dur=$($PY -c "print($steps*$DT)"); int=$($PY -c "print($steps*$DT/4)")
  dir=$WORK/ours_${model}_${p}_${cores}_$rep
  if [ "$model" = elastic ]; then sets=("${ELASTIC_SETS[@]}"); state=$WORK/prep_el_$p/seed_000_final.xyz
  else sets=("${FRICTION_SETS[@]}"); state=$WORK/prep_fr_$p/seed_000_final.xyz; fi
  local bind=()
  [ "$cores" -gt 1 ] && [ -z "${OMP_PROC_BIND:-}" ] && bind=(env OMP_PLACES=cores OMP_PROC_BIND=close)
  timed "$dir.log" "${bind[@]}" "$IMD" run "$(scene $p)" "${sets[@]}" "${COMMON[@]}" --threads "$cores" --init "$state" \
    --set run.duration="$dur" --set run.steady_start="$dur" --set output.series_interval="$int" \
    "${OURS_EXTRA[@]}" --out "$dir" --force || { echo "vs_lammps: IntruderMD failed:" >&2; tail -5 "$dir.log" >&2; exit 1; }
  read -r ns _ builds _ de < <($PY "$LDIR/report.py" ours "$dir")
  # Pairs within range + skin (1.4) per grain in the final state: what the Verlet list holds.
  local key=$WORK/neighs_${model}_$p
  [ -f "$key" ] || $PY "$LDIR/xyz2data.py" --pairs "$dir/seed_000_final.xyz" 1.4 | cut -d' ' -f1 > "$key"
  n=$($PY -c "import json; print(json.load(open('$dir/summary.json'))['grains'])")
  printf '%s\t%s\t%s\t%s\tours\t%s\t%s\t%s\t%s\t-\t%s\t%s\n' "$model" "$p" "$n" "$cores" "$rep" "$ns" \
    "$(cat "$key")" "$builds" "$de" "$OTHERS" >> "$RAW"
  log "ours   $model phi $p cores $cores rep $rep: $ns ns/particle-step (others used $OTHERS cores)"
  rm -f "$dir"/*.xyz
}
run_lammps() {
  local model=$1 p=$2 cores=$3 rep=$4 steps=$5 out input vars
  out=$WORK/lammps_${model}_${p}_${cores}_$rep.log
  if [ "$model" = elastic ]; then
    input=$LDIR/elastic.in
    vars=(-var data "$WORK/el_$p.data" -var table "$WORK/coreshell.table" -var ntable $NTABLE)
  else
    input=$LDIR/granular.in
    vars=(-var data "$WORK/fr_$p.data" -var kn $KN -var gamman $GAMMAN -var xmu $XMU)
  fi
  vars+=(-var steps "$steps" -var thermo $((steps / 4)))
  local cmd=("$LMP"); [ "$cores" -gt 1 ] && cmd=("${MPIRUN[@]}" "$LMP")
  timed "$out" "${cmd[@]}" -nocite -log none -in "$input" "${vars[@]}" \
    || { echo "vs_lammps: LAMMPS failed, see $out:" >&2; tail -5 "$out" >&2; KEEP=1; trap - EXIT; exit 1; }
  local ns neighs builds cpu de n
  read -r ns neighs builds cpu de < <($PY "$LDIR/report.py" lammps "$out")
  n=$(sed -n 's/.*steps with \([0-9]*\) atoms.*/\1/p' "$out")
  printf '%s\t%s\t%s\t%s\tlammps\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$model" "$p" "$n" "$cores" "$rep" "$ns" \
    "$neighs" "$builds" "$cpu" "$de" "$OTHERS" >> "$RAW"
  log "LAMMPS $model phi $p cores $cores rep $rep: $ns ns/particle-step ($cpu% CPU, others used $OTHERS cores)"
}

# --- Alternating runs ---------------------------------------------------------------------------
T0=$(date +%s)
for p in 045 030 010; do
  for cores in 1 2; do
    for rep in $(seq "$REPS"); do
      quiet_gate
      run_ours elastic $p $cores "$rep" "${STEPS_EL[$p]}"
      run_lammps elastic $p $cores "$rep" "${STEPS_EL[$p]}"
    done
  done
done
for p in "${FR_PHIS[@]}"; do
  for cores in 1 2; do
    for rep in $(seq "$REPS"); do
      quiet_gate
      run_ours friction $p $cores "$rep" $STEPS_FR
      run_lammps friction $p $cores "$rep" $STEPS_FR
    done
  done
done
ELAPSED=$(( $(date +%s) - T0 ))

# --- Report -------------------------------------------------------------------------------------
sed -i -e "s/^elastic\t010/elastic (same model)\t0.10/; s/^elastic\t030/elastic (same model)\t0.30/" \
       -e "s/^elastic\t045/elastic (same model)\t0.465/" \
       -e "s/^friction\t045/frictional PROXY\t0.465/; s/^friction\t030/frictional PROXY\t0.30/" "$RAW"
TABLE=$($PY "$LDIR/report.py" table "$RAW")
GIT=$(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo unknown)
VERSION=$("$IMD" --version 2>/dev/null | head -1)
LVER=$(sed -n 's/^LAMMPS (\(.*\))$/\1/p' "$(ls "$WORK"/lammps_*.log | head -1)")
CPU=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
GUARD=$(awk '$1 == "guard" {print $3; exit}' "$WORK/prep_el_045/scene.toml")
{
  echo "# IntruderMD vs LAMMPS (issue 4)"
  echo
  echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC'); machine: $CPU, $(nproc) cores; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "- command: \`make bench-lammps\` (bench/vs_lammps.sh), REPS=$REPS; $ELAPSED s of runs, of which $GATE_WAITED s waiting for a quiet machine"
  echo "- IntruderMD: $VERSION ($IMD; checkout at $GIT); LAMMPS $LVER (Debian lammps, \`lmp\`), $(mpirun --version 2>/dev/null | head -1)"
  echo
  echo "ns per particle-step = wall-clock time of the time loop / (particles x steps), median of $REPS"
  echo "alternating runs (ours, LAMMPS, ours, LAMMPS, ...); min-max in parentheses. LAMMPS/ours > 1:"
  echo "IntruderMD is faster. Cores: IntruderMD uses OpenMP threads (\`--threads T --jobs 1\`);"
  echo "LAMMPS uses MPI ranks (\`mpirun -np 2 --bind-to core\`), because Debian's build has no OPENMP package."
  echo
  echo "$TABLE"
  echo
  echo "## Notes"
  echo
  echo "- Elastic rows: the same model in both codes. V(r) = 10((1.1-r)/(r-1))^2, mu = 0, no noise,"
  echo "  no intruder, box 70 x 30 x 30, dt = $DT, skin 0.3 (LAMMPS: \`neighbor 0.3 bin\`,"
  echo "  \`neigh_modify every 1 delay 0 check yes\`); steps per run: ${STEPS_EL[010]} / ${STEPS_EL[030]} / ${STEPS_EL[045]} at phi 0.10 / 0.30 / 0.465."
  echo "  LAMMPS: \`pair_style table linear $NTABLE\`, $NTABLE points evenly spaced in r^2 from r = $TABLE_RLO"
  echo "  to 1.1 (the layout LAMMPS uses internally, so only its linear interpolation approximates V)."
  echo "  Common state: IntruderMD, seed base 1, elastic preparation of $PREP_DURATION time units from its random"
  echo "  placement, converted to a LAMMPS data file (atom_style atomic, mass 1, velocities), and run by"
  echo "  IntruderMD through \`--init\` (no preparation)."
  echo "- Frictional rows are a PROXY for the cost of a frictional DEM step, not the same model."
  echo "  Ours: the full model (mu = 0.1, xi = 1, n_kick = 200, intruder k = 3, F = 100) from a state"
  echo "  prepared as above followed by 1000 steps of the full model. LAMMPS: the same grains (intruder"
  echo "  left out, no noise), atom_style sphere, diameter 1.1, mass 1 (inertia 0.121 instead of our"
  echo "  0.1), \`pair_style gran/hooke/history $KN NULL $GAMMAN NULL $XMU 1\`, \`fix nve/sphere\`,"
  echo "  $STEPS_FR steps. The LAMMPS granular system cools fast (no heating), so its list is rebuilt less often."
  echo "- IntruderMD runs with its scene defaults, including its step guard (integration.guard = $GUARD;"
  echo "  LAMMPS has no equivalent)${OURS_SETS:+, plus \`$OURS_SETS\`}."
  echo "- IntruderMD's time is run.json's production phase (ns_per_particle_step_per_core / threads):"
  echo "  it includes the first list build and force evaluation and 5 rows of observables (energy,"
  echo "  temperatures), a few steps' worth in $STEPS_FR or more. LAMMPS's is the \"Loop time\" line"
  echo "  (setup excluded, 5 thermo rows included)."
  echo "- Neighbours per particle: LAMMPS's \"Ave neighs/atom\" (half list, range 1.4, at the last build);"
  echo "  ours: grain pairs closer than 1.4 per grain in IntruderMD's final state (the list's range;"
  echo "  counted by bench/lammps/xyz2data.py --pairs)."
  echo "- The machine is shared. Before each pair of runs the script waited up to $GATE_MAX s for other"
  echo "  processes to use at most $GATE_BUSY cores; \"others' cores\" is the median number of cores other"
  echo "  processes used during the runs (/proc/stat busy time minus the run's own CPU time, over its"
  echo "  wall time, whole process), \"LAMMPS %CPU\" LAMMPS's own CPU-use figure. Rows with others'"
  echo "  cores well above 0 are contaminated; the 2-core rows suffer most, because a descheduled"
  echo "  OpenMP thread or MPI rank stalls its partner at every synchronisation. IntruderMD has about"
  echo "  five per step (kick+drift, list check, forces with its reduction, kick) and libgomp spins while"
  echo "  waiting, so one busy core elsewhere can make its 2-thread step several times slower than serial."
  echo "- Pinning: LAMMPS ranks \`--bind-to core\`; IntruderMD's 2-thread runs OMP_PLACES=cores"
  echo "  OMP_PROC_BIND=close (unless OMP_PROC_BIND was set: ${OMP_PROC_BIND:-not set})."
} > "$RESULTS"
cat "$RESULTS"
log "table written to $RESULTS"
