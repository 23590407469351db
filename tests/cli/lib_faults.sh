# Shared rule of the fault-injection tests (source it from a test script). Every failing call must
# (1) exit with the expected non-zero code, (2) say why in one line that names the file or key,
# (3) create no path outside the run's own directories, (4) leave every existing byte as it was
# (a hash of the surrounding tree before and after), and (5) leave no result that looks complete
# (no summary.json written or changed).
#
#   faults_begin                      a scratch tree in $work (removed at exit), cwd $work/cwd
#   expect_fault CODE PATTERN OWN -- command...
#       runs the command and checks the rule; OWN is a colon-separated list of absolute path
#       patterns (find -path syntax) the call may create or change ("" for none: nothing may
#       change at all). PATTERN is a grep -E pattern the one error line must match.
#   faults_end                        prints the tally; returns non-zero when a case failed
#
# For a failing call the test runs itself (one stopped by a signal, one whose message is not an
# error line), the same rule on the tree:
#   state=$(faults_state OWN); ...the call...; faults_unchanged "$state" OWN "what"
#
# Checks of their own use faults_fail "why" and faults_pass.

faults_fails=0
faults_passes=0
faults_name=${faults_name:-faults}

faults_begin() {
  work=$(mktemp -d)
  trap 'faults_cleanup' EXIT
  mkdir -p "$work/cwd"
  cd "$work/cwd" || exit 1
}

# Unmounts whatever a test mounted under $work, then removes the tree.
faults_cleanup() {
  cd /
  if [ -n "${work:-}" ]; then
    for m in $(awk -v w="$work" 'index($2, w) == 1 { print $2 }' /proc/mounts | sort -r); do umount "$m" 2> /dev/null; done
    rm -rf "$work"
  fi
}

faults_fail() { echo "$faults_name: FAIL: $*"; faults_fails=$((faults_fails + 1)); }
faults_pass() { faults_passes=$((faults_passes + 1)); }

# One line per path under $work outside the OWN patterns: its type and, for a file, its hash.
faults_tree() {
  local own=$1 args=() p
  IFS=: read -r -a pats <<< "$own"
  for p in "${pats[@]}"; do [ -n "$p" ] && args+=(-path "$p" -prune -o); done
  find "$work" "${args[@]}" -print 2> /dev/null | sort | while IFS= read -r f; do
    if [ -L "$f" ]; then echo "l $f -> $(readlink "$f")"
    elif [ -f "$f" ]; then echo "f $f $(sha256sum < "$f" | cut -c1-16)"
    elif [ -d "$f" ]; then echo "d $f"
    else echo "o $f"; fi
  done
}

# Every summary.json in the tree with its hash (the result files that look complete).
faults_summaries() {
  find "$work" -name summary.json -print 2> /dev/null | sort | while IFS= read -r f; do
    echo "$f $(sha256sum < "$f" | cut -c1-16)"
  done
}

# The tree outside OWN and every summary.json, as faults_unchanged compares them.
faults_state() {
  faults_tree "$1"
  echo "summary.json files:"
  faults_summaries
}

# Passes the case, or fails it (and returns 1) when the tree outside OWN changed or a
# summary.json was written or changed since `state` was taken.
faults_unchanged() {
  local before=$1 own=$2 what=$3 after
  after=$(faults_state "$own")
  if [ "$before" = "$after" ]; then faults_pass; return 0; fi
  faults_fail "$what: changed the tree outside its own directory, or wrote a summary.json:"
  diff <(echo "$before") <(echo "$after") | sed 's/^/    /' | head -20
  return 1
}

expect_fault() {
  local code=$1 pattern=$2 own=$3
  shift 4  # code, pattern, own, --
  local before sums out rc lines
  before=$(faults_tree "$own")
  sums=$(faults_summaries)
  out=$("$@" 2>&1 > /dev/null); rc=$?
  local what="'$*'"
  if [ ! -d "$work/cwd" ]; then
    echo "$faults_name: FAIL: aborting: $what deleted the test's working directory"; faults_fails=$((faults_fails + 1))
    faults_end; exit 1
  fi
  if [ "$rc" -ne "$code" ]; then
    faults_fail "$what: exit $rc, expected $code; stderr: $out"; return 1
  fi
  lines=$(grep -c '^intrudermd:' <<< "$out")
  if [ "$lines" -ne 1 ] || ! grep '^intrudermd:' <<< "$out" | grep -qE -- "$pattern"; then
    faults_fail "$what: expected one error line matching '$pattern'; stderr: $out"; return 1
  fi
  local after
  after=$(faults_tree "$own")
  if [ "$before" != "$after" ]; then
    faults_fail "$what: changed the tree outside its own directory:"
    diff <(echo "$before") <(echo "$after") | sed 's/^/    /' | head -20
    return 1
  fi
  if [ "$sums" != "$(faults_summaries)" ]; then
    faults_fail "$what: wrote a summary.json (a result that looks complete) although it failed"; return 1
  fi
  faults_pass
  return 0
}

faults_end() {
  echo "$faults_name: $faults_passes passed, $faults_fails failed"
  [ "$faults_fails" -eq 0 ]
}
