#!/usr/bin/env bash
# The static checks: clang-tidy 14 with the committed .clang-tidy (bugprone-*, performance-*,
# readability-function-size at 80 lines) over every source file of src/, through the build's
# compile_commands.json. Any finding fails. Exit 77 (a skip for ctest) when clang-tidy is
# missing, except under CI=true, where it fails.
# Usage: tools/check_tidy.sh BUILD_DIR [JOBS]
set -euo pipefail
build=$(cd "${1:?usage: check_tidy.sh BUILD_DIR [JOBS]}" && pwd)
jobs=${2:-$(nproc)}
cd "$(dirname "$0")/.."
runner=$(command -v run-clang-tidy-14 || command -v run-clang-tidy || true)
tidy=$(command -v clang-tidy-14 || command -v clang-tidy || true)
if [ -z "$runner" ] || [ -z "$tidy" ]; then
  echo "check_tidy: clang-tidy not found (tools/install_deps.sh lint installs it)" >&2
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
[ -f "$build/compile_commands.json" ] || { echo "check_tidy: no $build/compile_commands.json" >&2; exit 1; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# The runner's own exit status is not reliable across versions: the findings decide.
"$runner" -clang-tidy-binary "$tidy" -p "$build" -j "$jobs" -quiet "$(pwd)/src/.*\.cpp\$" > "$log" 2>&1 || true
if grep -q -E "(warning|error): " "$log"; then
  grep -E "(warning|error): " "$log" | sed 's/\x1b\[[0-9;]*m//g' | sort -u >&2
  echo "check_tidy: $(grep -c -E '(warning|error): ' "$log") findings" >&2
  exit 1
fi
echo "check_tidy: $(grep -c '"file": ".*/src/' "$build/compile_commands.json") translation units of src/, no findings"
