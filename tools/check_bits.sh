#!/usr/bin/env bash
# Bit-identity check: runs the same short cases with the binary of a reference commit and with
# NEW (default: build/intrudermd) and compares final states and series value by value
# (tools/compare_runs.py; docs/design/bit_identity.md says what and why).
#
#   tools/check_bits.sh REF [NEW]        or   make check-bits REF=<commit>
#
# The reference binary is built once per commit from a temporary git worktree, with the compiler
# and flags of Makefile.inc (CXX, OPTFLAGS, ARCHFLAGS from the environment override them), and
# kept in $CHECK_BITS_DIR (default build/check-bits/<commit>/intrudermd). CASES="default guarded"
# runs a subset; THREADS="1" one thread count. Exit 0: every case has the same physics.
set -euo pipefail

usage() { echo "usage: tools/check_bits.sh REF [NEW_BINARY]" >&2; exit 2; }
[ $# -ge 1 ] && [ $# -le 2 ] || usage
root=$(git rev-parse --show-toplevel)
ref=$(git -C "$root" rev-parse --verify --quiet "$1^{commit}") || { echo "check_bits: $1 is not a commit" >&2; exit 2; }
new=$(realpath "${2:-$root/build/intrudermd}")
[ -x "$new" ] || { echo "check_bits: no binary $new (make build)" >&2; exit 2; }
cache=${CHECK_BITS_DIR:-$root/build/check-bits}

# The flags of this checkout's Makefile.inc, unless the environment sets them.
machine() { make -s --no-print-directory -C "$root" -f Makefile.inc -f - print <<< $'print:\n\t@echo $('"$1"')'; }
cxx=${CXX:-$(machine CXX)}
optflags=${OPTFLAGS:-$(machine OPTFLAGS)}
archflags=${ARCHFLAGS:-$(machine ARCHFLAGS)}
stamp="$cxx | $optflags | $archflags"

refdir=$cache/$ref
refbin=$refdir/intrudermd
if [ -x "$refbin" ] && [ "$(cat "$refdir/flags" 2> /dev/null)" = "$stamp" ]; then
  echo "check_bits: reference $ref (cached binary $refbin)"
else
  echo "check_bits: building the reference $ref ($stamp)"
  rm -rf "$refdir"
  mkdir -p "$refdir"
  tree=$refdir/src
  git -C "$root" worktree add --detach --quiet "$tree" "$ref"
  trap 'git -C "$root" worktree remove --force "$tree" 2> /dev/null || true' EXIT
  launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$tree" -B "$refdir/build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release \
        -DINTRUDERMD_OPTFLAGS="$optflags" -DINTRUDERMD_ARCHFLAGS="$archflags" "${launcher[@]}" > "$refdir/build.log"
  cmake --build "$refdir/build" --target intrudermd -j "${JOBS:-2}" >> "$refdir/build.log" 2>&1 \
    || { tail -20 "$refdir/build.log"; echo "check_bits: the reference does not build" >&2; exit 1; }
  cp "$refdir/build/intrudermd" "$refbin"
  rm -rf "$refdir/build"
  git -C "$root" worktree remove --force "$tree"
  trap - EXIT
  echo "$stamp" > "$refdir/flags"
fi

# The cases: each a scene and its keys, short enough that the whole check takes a few minutes.
# guarded: a large force whose impacts the guard sub-steps; books: the energy books off; longprep:
# the scenes' full preparation, whose temperature sets the spins at t = 0 (docs/design/bit_identity.md).
short=(--set output.series_interval=0.05 --set run.steady_start=0)
case_args() {
  case $1 in
    default) echo "--set preparation.duration=0.5 --set run.duration=0.5" ;;
    paper465) echo "$root/data/scenes/paper_phi045_k3.toml --set box.lengths=[16.0,10.0,10.0]
                    --set grains.count=0 --set grains.phi=0.4653 --set preparation.duration=0.2
                    --set run.duration=0.3" ;;
    guarded) echo "--set drive.force=3000 --set preparation.duration=0.2 --set run.duration=0.3" ;;
    books) echo "--set integration.books=0 --set preparation.duration=0.5 --set run.duration=0.5" ;;
    longprep) echo "--set box.lengths=[120.0,15.0,15.0] --set grains.phi=0.1 --set drive.force=1
                    --set seeds.base=1 --set preparation.initial_speed=1.0
                    --set preparation.duration=50 --set run.duration=0.5" ;;
    *) echo "check_bits: unknown case $1" >&2; exit 2 ;;
  esac
}

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Idle OpenMP threads sleep instead of spinning: the same bits, and no crawl on a busy machine.
export OMP_WAIT_POLICY=passive
failed=0
for c in ${CASES:-default paper465 guarded books longprep}; do
  read -r -a args <<< "$(case_args "$c" | tr '\n' ' ')"
  for t in ${THREADS:-1 2}; do
    for side in ref new; do
      bin=$refbin; [ $side = new ] && bin=$new
      out=$work/$c-$t-$side
      # Two seeds: a change seen through a rounding (the prepared temperature through the spins'
      # scale, docs/design/bit_identity.md) shows in about half the seeds.
      if ! "$bin" run "${args[@]}" "${short[@]}" --seeds 2 --threads "$t" --jobs 1 --cache none --quiet \
           --out "$out" > "$out.log" 2>&1; then
        cat "$out.log"; echo "check_bits: $c on $t thread(s): the $side binary failed" >&2; exit 1
      fi
    done
    echo "case $c, $t thread(s):"
    # The guarded case means something only if the guard sub-stepped (run.json, when it says).
    if [ "$c" = guarded ] && grep -q '"guard_substeps": 0,' "$work/$c-$t-ref/run.json" 2> /dev/null; then
      echo "check_bits: the guarded case took no sub-steps: raise its drive.force" >&2; failed=1
    fi
    /usr/bin/python3 "$root/tools/compare_runs.py" "$work/$c-$t-ref" "$work/$c-$t-new" || failed=1
  done
done
if [ $failed -ne 0 ]; then
  echo "check_bits: FAIL: trajectories differ from $ref"
  exit 1
fi
echo "check_bits: ok: every case has the physics of $ref bit for bit"
