#!/usr/bin/env bash
# The command line, as a table: each row is an invocation, its exit code and a pattern its output
# must contain (extended regex; stdout for exit 0, stderr otherwise). Every failure is one line on
# stderr with nothing on stdout; every --help and --version goes to stdout and exits 0.
set -u
bin="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fails=0; passes=0
row() {  # row RC PATTERN ARGS...
  local want="$1" pattern="$2"; shift 2
  local rc
  "$bin" "$@" >out.txt 2>err.txt; rc=$?
  local stream=out.txt
  [ "$want" -ne 0 ] && stream=err.txt
  local why=""
  [ "$rc" -ne "$want" ] && why="exit $rc, expected $want"
  [ -z "$why" ] && ! grep -Eq -- "$pattern" "$stream" && why="no match for '$pattern' in $stream"
  if [ -z "$why" ] && [ "$want" -ne 0 ]; then
    [ -s out.txt ] && why="a failure printed on stdout"
    [ "$(wc -l <err.txt)" -ne 1 ] && why="the error is not one line"
  fi
  if [ -n "$why" ]; then
    echo "FAIL: intrudermd $* : $why"; sed 's/^/  out: /' out.txt | head -5; sed 's/^/  err: /' err.txt | head -5
    fails=$((fails+1))
  else passes=$((passes+1)); fi
}

mkdir -p sweeps scenes
printf '[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[seeds]\ncount = 2\n' > small.toml
printf 'scene = "small.toml"\n[vary]\n"drive.force" = [1.0, 2.0]\n' > sw.toml
cp small.toml scenes/small.toml
printf 'scene = "small.toml"\n[vary]\n"drive.force" = [1.0, 2.0, 3.0]\n' > sweeps/three.toml
printf 'scene = "nowhere.toml"\n[vary]\n"drive.force" = [1.0]\n' > sweeps/lost.toml

# Help and version: stdout, exit 0, the exit codes documented on every command.
exits='Exit codes:'
row 0 "Usage: intrudermd \[OPTIONS\] SUBCOMMAND" --help
row 0 "Usage: intrudermd" -h
for c in run scene keys sweep analyze figures; do
  row 0 "Usage: intrudermd $c" "$c" --help
  row 0 "$exits" "$c" -h
  row 0 "75 +stopped by SIGTERM" "$c" --help
done
row 0 "^intrudermd [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-z.-]+," --version
row 0 "^intrudermd [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-z.-]+," -V
row 0 "--set SECTION.KEY=VALUE" sweep --help
row 0 "--seeds N" sweep --help
row 0 "--emit-slurm" sweep --help
[ -e runs ] && { echo "FAIL: --help created runs/"; fails=$((fails+1)); }

# Commands and arguments that do not exist.
row 2 "no command given" 
row 2 "unknown command 'walk'" walk
row 2 "unknown option --bogus" --bogus
row 2 "unknown option --sedes; did you mean --seeds\?" run --sedes 3
row 2 "unknown option --forse; did you mean --force\?" run --forse
row 2 "unknown option --frobnicate \(intrudermd run --help" run --frobnicate=2
row 2 "unexpected argument 'b.toml'" run a.toml b.toml
row 2 "unexpected argument 'extra'" keys extra
row 2 "unknown option --seeds" keys --seeds 2

# Values out of range name the option and the range, in both spellings.
row 2 "--seeds: 0 is not an integer in \[1, 100000\]" run --seeds 0
row 2 "--seeds: 0 is not an integer in \[1, 100000\]" run --seeds=0
row 2 "--seeds: abc is not an integer in \[1, 100000\]" scene --seeds=abc
row 2 "--seeds: 2.5 is not an integer in \[1, 100000\]" sweep sw.toml --list-tasks --seeds 2.5
row 2 "--threads: 0 is not an integer in \[1, 4096\]" run --threads 0
row 2 "--jobs: 5000 is not an integer in \[1, 4096\]" sweep sw.toml --jobs=5000
row 2 "--checkpoint-wall: -1 is not a number in \[0, 1e\+12\]" run --checkpoint-wall -1
row 2 "--checkpoint-every: inf is not a number in \[0, 1e\+12\]" run --checkpoint-every inf
row 2 "--phi-j: 1 is not a number in \(0, 1\)" analyze . --phi-j 1
row 2 "--phi-j: 0 is not a number in \(0, 1\)" figures . --phi-j=0
row 2 "--cpus: 0 is not an integer in \[1, 4096\]" sweep sw.toml --emit-slurm --cpus 0
row 2 "--task: -1 is not an integer in \[0, 100000000\]" sweep sw.toml --task=-1
row 2 "--seeds" run --seeds
row 2 "--resume and --force contradict" run --resume --force --out o1

# --opt=value and --opt value mean the same.
row 0 "^force = 7.0 " scene --set drive.force=7
row 0 "^force = 7.0 " scene --set=drive.force=7
row 0 "^count = 3 " scene --seeds 3
row 0 "^count = 3 " scene small.toml --seeds=3 --set=drive.mu=0.2
row 0 "^mu = 0.2 " scene small.toml --seeds=3 --set=drive.mu=0.2
row 2 "--set intruder.size=3: unknown key intruder.size" run --set=intruder.size=3 --out o2

# sweep takes --set and --seeds as run does, at every point.
row 0 "^3 1 1 drive.force=2.0 pending" sweep sw.toml --list-tasks
row 0 "^5 1 2 drive.force=2.0 pending" sweep sw.toml --list-tasks --seeds 3
row 0 "^1 1 0 drive.force=2.0 pending" sweep sw.toml --list-tasks --set=seeds.count=1
row 0 "^0-5$" sweep sw.toml --pending --seeds=3
row 2 "--set drive.force=3: sw.toml varies drive.force" sweep sw.toml --list-tasks --set drive.force=3
row 2 "--set drive.mu=9: .*drive.mu = 9 is out of range" sweep sw.toml --list-tasks --set drive.mu=9
row 2 "cannot be combined" sweep sw.toml --merge --task 0
row 2 "go with --emit-slurm" sweep sw.toml --cpus 4
row 2 "sweep: no sweep file given" sweep --pending
row 0 "4 tasks; Slurm scripts in" sweep sw.toml --emit-slurm --out=s1 --seeds=2 --set=drive.mu=0.2 --binary=/bin/true
for f in s1/slurm/array.sbatch s1/slurm/merge.sbatch s1/slurm/submit.sh; do
  if ! grep -q -- "--set 'drive.mu=0.2' --set 'seeds.count=2'" "$f"; then
    echo "FAIL: $f does not pass the command line's --set and --seeds on"; fails=$((fails+1))
  fi
done
# The fingerprint in the scripts is the one of the sweep with the same overrides.
fp=$(grep -o -- '--fingerprint [0-9a-f]*' s1/slurm/array.sbatch | head -1 | cut -d' ' -f2)
row 0 "^0-3$" sweep sw.toml --pending --out=s1 --seeds=2 --set=drive.mu=0.2 --fingerprint "$fp"
row 2 "the sweep changed since its Slurm scripts" sweep sw.toml --pending --out=s1 --fingerprint "$fp"

# Sweeps find their scene beside them or in scenes/ next to their directory, from any directory.
mkdir elsewhere
(cd elsewhere && "$bin" sweep ../sweeps/three.toml --list-tasks >../out.txt 2>../err.txt)
if ! grep -q "^5 2 1 drive.force=3.0 pending" out.txt; then
  echo "FAIL: sweeps/three.toml did not find scenes/small.toml from another directory"; cat err.txt; fails=$((fails+1))
fi
row 2 "sweeps/lost.toml: scene file nowhere.toml not found \(looked for sweeps/nowhere.toml, scenes/nowhere.toml, .*share/intrudermd/scenes/nowhere.toml" sweep sweeps/lost.toml --list-tasks

# A real run, options in both spellings; no output directory left by the failures above.
row 0 "^V_s = " run small.toml --seeds=1 --out=r1 --set run.duration=0.02 --set=run.steady_start=0 \
  --set preparation.duration=0.02 --cache none --quiet --threads=1 --jobs 1
[ -f r1/summary.json ] || { echo "FAIL: the run wrote no r1/summary.json"; fails=$((fails+1)); }
for d in o1 o2; do
  [ -e "$d" ] && { echo "FAIL: bad input left output directory $d"; fails=$((fails+1)); }
done
echo "cli table: $passes passed, $fails failed"
[ $fails -eq 0 ]
