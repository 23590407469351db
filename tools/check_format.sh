#!/usr/bin/env bash
# The formatting rule: every C++ file of src/, include/, tests/ and bench/ is as the committed
# .clang-format (clang-format 14, Debian's) writes it. Prints each file that differs and the fix.
# Exit 77 (a skip for ctest) when clang-format is missing, except under CI=true, where it fails.
# Usage: tools/check_format.sh [SOURCE_DIR]
set -euo pipefail
root=${1:-$(dirname "$0")/..}
cd "$root"
tool=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$tool" ]; then
  echo "check_format: clang-format not found (tools/install_deps.sh lint installs it)" >&2
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
version=$("$tool" --version | sed -n 's/.*version \([0-9]*\)\..*/\1/p')
if [ "$version" != 14 ]; then
  # Another major version formats some constructs differently: its verdict is not the rule's.
  echo "check_format: $tool is clang-format $version; the rule is clang-format 14's" >&2
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
mapfile -t files < <(find src include tests bench -type f \( -name '*.cpp' -o -name '*.hpp' \) | sort)
bad=()
for f in "${files[@]}"; do
  "$tool" --style=file --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'check_format: not formatted: %s\n' "${bad[@]}" >&2
  echo "check_format: to fix: $tool -i ${bad[*]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted as .clang-format says"
