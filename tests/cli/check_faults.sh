#!/usr/bin/env bash
# Fault injection against real intrudermd processes: --force on what is not a run of ours, bad
# inputs under --force, scene names that would leave runs/, a disk that fills up or runs out of
# inodes, results that are not complete. Each failing call is held to the rule of lib_faults.sh.
set -u
bin=$1
faults_name=check_faults
. "$(dirname "$0")/lib_faults.sh"
faults_begin
tiny=(--set "box.lengths=[12.0,8.0,8.0]" --set preparation.duration=1 --set run.duration=2
      --set run.steady_start=1 --seeds 2 --threads 1 --jobs 2 --quiet)
printf '[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n' > scene.toml
echo "my notes" > notes.txt
hash_of() { (cd "$1" && find . -print | sort | while IFS= read -r f; do [ -f "$f" ] && echo "$f $(sha256sum < "$f")"; done) | sha256sum; }

# --- --force replaces only a run directory of ours ----------------------------------------------
# The working directory and its ancestors, in a sandbox of their own (a build without the rule
# empties them; the cases after it then still run). The root directory is left to the unit test of
# check_replaceable: no test may hand `--out / --force` to a build that might obey it.
mkdir -p "$work/box/inner" && cp scene.toml notes.txt "$work/box/inner/"
cd "$work/box/inner"
expect_fault 2 "\.: --force refuses to replace it: it is the working directory" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out . --force
expect_fault 2 "--force refuses to replace it: it holds the working directory" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out "$work/box" --force
cd "$work/cwd"
# $HOME, even when it looks like a run directory.
mkdir -p "$work/home" && touch "$work/home/.intrudermd-run"
expect_fault 2 "home: --force refuses to replace it: it is \\\$HOME" "" -- \
  env HOME="$work/home" "$bin" run scene.toml "${tiny[@]}" --cache none --out "$work/home" --force
expect_fault 2 "notes.txt: --force refuses to replace it: it is a file" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out notes.txt --force
mkdir thesis && echo "chapter 3" > thesis/ch3.tex
expect_fault 2 "thesis: --force refuses to replace it: intrudermd did not create it" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out thesis --force
ln -s thesis link
expect_fault 2 "link: --force refuses to replace it: it is a symbolic link" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out link --force
mkdir -p half && cp scene.toml half/scene.toml   # a scene.toml alone does not make a run directory
expect_fault 2 "half: --force refuses to replace it: intrudermd did not create it" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out half --force

# A complete run, then --force with bad inputs: the old run survives byte for byte.
"$bin" run scene.toml "${tiny[@]}" --cache none --out old > /dev/null 2>&1 || faults_fail "the reference run failed"
[ -f old/.intrudermd-run ] && faults_pass || faults_fail "a run directory has no marker"
old_hash=$(hash_of old)
# A state of another size (here the scene's rows and 40 more): refused, not run under the scene's N.
n_scene=$(head -1 old/seed_000_final.xyz)
{ echo $((n_scene + 40)); sed -n 2p old/seed_000_final.xyz; sed -n '3,$p' old/seed_000_final.xyz; \
  sed -n '3,$p' old/seed_000_final.xyz | head -40; } > big.xyz
expect_fault 2 "big.xyz: $((n_scene + 40)) particles, the scene needs $n_scene" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out old --force --init big.xyz
echo "garbage" > bad.xyz
expect_fault 2 "bad.xyz" "" -- "$bin" run scene.toml "${tiny[@]}" --cache none --out old --force --init bad.xyz
expect_fault 2 "missing.xyz: cannot open the state file" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out old --force --init missing.xyz
expect_fault 2 "notes.txt: --cache must be a directory" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache notes.txt --out old --force
expect_fault 2 "notes.txt/sub: --cache cannot be created" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache notes.txt/sub --out old --force
expect_fault 2 "--force refuses to replace it: it holds .*old/seed_000_final.xyz" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache none --out old --force --init old/seed_000_final.xyz
cp scene.toml old/my_scene.toml
expect_fault 2 "--force refuses to replace it: it holds old/my_scene.toml" "" -- \
  "$bin" run old/my_scene.toml "${tiny[@]}" --cache none --out old --force
rm old/my_scene.toml
expect_fault 2 "--force refuses to replace it: it holds old/cache" "" -- \
  "$bin" run scene.toml "${tiny[@]}" --cache old/cache --out old --force
[ "$(hash_of old)" = "$old_hash" ] && faults_pass || faults_fail "the old run changed under refused --force calls"

# --force on a run of ours replaces it whole, through a sibling swapped in at the end.
echo stale > old/seed_009.csv
"$bin" run scene.toml "${tiny[@]}" --cache none --out old --force > /dev/null 2>&1 || faults_fail "--force on a run of ours failed"
if [ -e old/seed_009.csv ] || [ ! -f old/summary.json ] || [ ! -f old/.intrudermd-run ]; then
  faults_fail "--force did not replace the old run with a complete new one"
else faults_pass; fi
ls -d old.* > /dev/null 2>&1 && faults_fail "--force left a staging directory: $(ls -d old.*)" || faults_pass
# A run written before the marker existed (scene.toml and run.json) is ours too.
rm old/.intrudermd-run
"$bin" run scene.toml "${tiny[@]}" --cache none --out old --force > /dev/null 2>&1 && faults_pass ||
  faults_fail "--force refused an older run directory (scene.toml and run.json)"

# --- names that would leave runs/ -----------------------------------------------------------------
printf 'name = ""\n[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n' > empty_name.toml
printf 'name = "../x"\n[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n' > dotdot_name.toml
printf 'name = "a/b"\n[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n' > slash_name.toml
mkdir -p runs/prepared runs/other && echo keep > runs/other/x
expect_fault 2 'empty_name.toml: name = "" is empty' "" -- "$bin" run empty_name.toml "${tiny[@]}" --force
expect_fault 2 'dotdot_name.toml: name = "../x" contains' "" -- "$bin" run dotdot_name.toml "${tiny[@]}" --force
expect_fault 2 'slash_name.toml: name = "a/b" contains' "" -- "$bin" run slash_name.toml "${tiny[@]}" --force
printf 'name = "../up"\nscene = "scene.toml"\n[vary]\n"drive.force" = [1.0]\n' > dotdot_sweep.toml
expect_fault 2 'dotdot_sweep.toml: name = "../up" contains' "" -- "$bin" sweep dotdot_sweep.toml --quiet

# --- analyze takes complete results only -----------------------------------------------------------
cp -r old incomplete && rm incomplete/run.json
expect_fault 2 "incomplete: not a complete result \(summary.json without its run.json" "" -- \
  "$bin" analyze incomplete --out "$work/cwd/a.json"
cp -r old failed && echo "seed 0: disk full" > failed/FAILED
expect_fault 2 "failed: not a complete result \(FAILED" "" -- "$bin" analyze failed --out "$work/cwd/a.json"
rm -rf incomplete failed

# --- a disk that fills up, or runs out of inodes ---------------------------------------------------
# A small tmpfs per case (root only). Each size must give a complete run (exit 0, every output) or
# exit 5 with a message naming a file on that disk, no summary.json, and the failure marked.
disk_case() {  # disk_case LABEL MOUNT_OPTIONS
  local label=$1 opts=$2 mnt="$work/disk_$1"
  mkdir -p "$mnt"
  if ! mount -t tmpfs -o "$opts" tmpfs "$mnt" 2> /dev/null; then
    faults_fail "cannot mount a tmpfs ($opts)"; return
  fi
  local out rc
  out=$("$bin" run "$work/cwd/scene.toml" "${tiny[@]}" --cache "$mnt/cache" --out "$mnt/run" 2>&1 > /dev/null); rc=$?
  if [ $rc -eq 0 ]; then
    for f in summary.json run.json seeds.csv ensemble.csv seed_000.csv seed_001.csv seed_000_final.xyz; do
      [ -s "$mnt/run/$f" ] || { faults_fail "disk $label: exit 0 but $f is missing or empty"; umount "$mnt"; return; }
    done
    ls "$mnt"/run/*.tmp.* "$mnt"/cache/*.tmp.* > /dev/null 2>&1 && faults_fail "disk $label: temporaries left"
    echo "  disk $label: the run fits"
  elif [ $rc -eq 5 ] && grep -qE "^intrudermd: I/O error: (seed [0-9]+: )?$mnt/.*No space left on device" <<< "$out" &&
       [ "$(grep -c '^intrudermd:' <<< "$out")" -eq 1 ]; then
    if [ -e "$mnt/run/summary.json" ]; then faults_fail "disk $label: failed but left a summary.json"
    elif [ -d "$mnt/run" ] && [ ! -e "$mnt/run/FAILED" ] && ! grep -q "marker could not be written" <<< "$out"; then
      faults_fail "disk $label: failed without a FAILED marker or a word about it: $out"
    elif ls "$mnt"/run/*.tmp.* "$mnt"/cache/*.tmp.* > /dev/null 2>&1; then
      faults_fail "disk $label: temporaries left: $(ls "$mnt"/run/*.tmp.* "$mnt"/cache/*.tmp.* 2> /dev/null)"
    else
      faults_pass; echo "  disk $label: $(grep '^intrudermd:' <<< "$out" | cut -c1-150)"
    fi
  else
    faults_fail "disk $label: exit $rc, expected 0 or 5 with a one-line I/O error naming the file; got: $out"
  fi
  umount "$mnt"
}
mkdir -p "$work/probe"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=64k tmpfs "$work/probe" 2> /dev/null; then
  umount "$work/probe"
  for kb in 8 16 24 40 64 96 160 200 224 240 256 272 4096; do disk_case "size=${kb}k" "size=${kb}k"; done
  for n in 2 3 4 6 9 12 16; do disk_case "nr_inodes=$n" "size=4m,nr_inodes=$n"; done
  # --force on a disk with room for one run but not two: the old run survives byte for byte.
  mnt="$work/disk_force"; mkdir -p "$mnt"
  mount -t tmpfs -o size=320k tmpfs "$mnt"
  "$bin" run "$work/cwd/scene.toml" "${tiny[@]}" --cache none --out "$mnt/run" > /dev/null 2>&1 ||
    faults_fail "the first run on a 320k disk failed"
  h=$(hash_of "$mnt/run")
  out=$("$bin" run "$work/cwd/scene.toml" "${tiny[@]}" --cache none --out "$mnt/run" --force 2>&1 > /dev/null); rc=$?
  if [ $rc -ne 5 ] || ! grep -q "$mnt/run is unchanged" <<< "$out"; then
    faults_fail "--force on a full disk: exit $rc, expected 5 saying the old run is unchanged; got: $out"
  elif [ "$(hash_of "$mnt/run")" != "$h" ]; then faults_fail "--force on a full disk changed the old run"
  else faults_pass; echo "  --force on a full disk: $(grep '^intrudermd:' <<< "$out" | cut -c1-150)"; fi
  umount "$mnt"
else
  echo "$faults_name: SKIPPED the full-disk cases: they need root to mount a tmpfs"
  if [ "${CI:-}" = true ]; then faults_fail "the full-disk cases were skipped under CI=true"; fi
fi

# --- the prepared-state cache: a damaged entry is recomputed, with one line saying so -------------
"$bin" run scene.toml "${tiny[@]}" --cache cache --out c0 > c0.out 2> /dev/null || faults_fail "the cached run failed"
entry=$(ls cache/prep-*.xyz | head -1)
cp "$entry" entry.orig
vs=$(grep '^V_s' c0.out)
cache_case() {  # cache_case LABEL: the entry was damaged just before
  local label=$1 out rc
  out=$("$bin" run scene.toml "${tiny[@]}" --cache cache --out "c_$label" 2>&1 > "c_$label.out"); rc=$?
  if [ $rc -ne 0 ]; then faults_fail "cache $label: exit $rc: $out"; return; fi
  if [ "$(grep -c "$entry: prepared state not used (.*); recomputing it" <<< "$out")" -ne 1 ]; then
    faults_fail "cache $label: expected one line saying $entry is recomputed; got: $out"; return; fi
  if [ "$(grep '^V_s' "c_$label.out")" != "$vs" ]; then faults_fail "cache $label: V_s changed: $(grep '^V_s' "c_$label.out"), clean: $vs"; return; fi
  cmp -s "$entry" entry.orig || { faults_fail "cache $label: the recomputed entry differs from the original"; return; }
  faults_pass; echo "  cache $label: $(grep 'recomputing' <<< "$out" | sed "s|$work/cwd/||" | cut -c1-150)"
}
# One velocity edited (the 7th field of the first grain row).
awk 'NR == 3 { $7 = $7 + 0.25 } { print }' entry.orig > "$entry"; cache_case edited_velocity
head -c 5000 entry.orig > "$entry"; cache_case truncated
sed -E '2s/msd="?[^" ]*"?/msd=99/' entry.orig > "$entry"; cache_case edited_header
sed -E '2s/ checksum="?[0-9a-f]*"?//' entry.orig > "$entry"; cache_case no_checksum
# Temporaries: one of a process that died (removed), one of a running process and an unrelated file (kept).
sleep 0 & dead=$!; wait $dead
host=$(hostname)
touch "cache/prep-0.xyz.tmp.$host.$dead.123" "cache/prep-1.xyz.tmp.$host.$$.123" cache/notes.tmp
"$bin" run scene.toml "${tiny[@]}" --cache cache --out c_tmp > /dev/null 2>&1 || faults_fail "the run with stale temporaries failed"
if [ -e "cache/prep-0.xyz.tmp.$host.$dead.123" ]; then faults_fail "the temporary of a dead process was left"
elif [ ! -e "cache/prep-1.xyz.tmp.$host.$$.123" ] || [ ! -e cache/notes.tmp ]; then
  faults_fail "a temporary of a running process, or a file not ours, was removed"
else faults_pass; fi

faults_end
