#!/usr/bin/env bash
# Each bad input must exit non-zero with a one-line message naming what is wrong, and leave no
# output directory behind as if it were a result.
set -u
bin="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fails=0; passes=0
expect() {  # expect "pattern" command...
  local pattern="$1"; shift
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ $rc -eq 0 ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAIL: '$*' (exit $rc) should fail with '$pattern'; got: $out"; fails=$((fails+1))
  else passes=$((passes+1)); fi
}
printf '[grains]\nphi = 0.3\n[drive]\nforse = 1.0\n' > typo.toml
printf '[grains]\nphi = 0.3\n[box\n' > malformed.toml
printf '[grains]\nphi = 0.9\n' > range.toml
expect "typo.toml: unknown key drive.forse" "$bin" run typo.toml --out o1
expect "malformed.toml:3" "$bin" run malformed.toml --out o2
expect "grains.phi = 0.9 is out of range; allowed \[0, 0.55\]" "$bin" run range.toml --out o3
expect "integration.dt" "$bin" run --set integration.dt=0 --out o4
expect "unknown key intruder.size" "$bin" run --set intruder.size=3 --out o5
expect "cannot open the scene file" "$bin" run missing.toml --out o6
expect "unknown option --sedes" "$bin" run --sedes 3
expect "--seeds: 0 is not an integer in \[1, 100000\]" "$bin" run --seeds 0
mkdir existing
expect "output directory exists" "$bin" run --out existing --set run.duration=0.01 --set run.steady_start=0
expect "cannot create the output directory" "$bin" run --out /proc/imd_out --set run.duration=0.01 --set run.steady_start=0
expect "unknown command" "$bin" walk
# Sweeps: the task layer and the Slurm scripts.
printf '[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[seeds]\ncount = 2\n' > small.toml
printf 'scene = "small.toml"\n[vary]\n"drive.force" = [1.0, 2.0]\n' > sw.toml
expect "sw.toml has 4 tasks (0 to 3)" "$bin" sweep sw.toml --task 4 --out o7
expect "--time '2h': expected a Slurm time limit" "$bin" sweep sw.toml --emit-slurm --time 2h --out o8
expect "go with --emit-slurm" "$bin" sweep sw.toml --partition long --out o9
expect "cannot be combined" "$bin" sweep sw.toml --merge --task 0 --out o10
expect "the sweep changed since its Slurm scripts were written" "$bin" sweep sw.toml --task 0 --fingerprint 0123456789abcdef --out o11
expect "sweep: no sweep file given" "$bin" sweep --list-tasks
for d in o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11; do
  if [ -e "$d" ]; then echo "FAIL: bad input left output directory $d"; fails=$((fails+1)); fi
done
echo "cli: $passes passed, $fails failed"
[ $fails -eq 0 ]
