#!/usr/bin/env bash
# Installs the Debian packages IntruderMD needs when run as root; otherwise prints the exact
# apt-get line. Without --best-effort it then fails; with it (the Makefile's way) it goes on, and
# CMake names every library the build cannot find, so that a machine without Debian or without
# root (a cluster: docs/cluster.md) builds with what its modules provide.
# Usage: tools/install_deps.sh [--best-effort] [GROUP...]
#   (no group)  the build and test toolchain (what `make test` needs)
#   figures     gnuplot with the pngcairo and svg terminals and the font the scripts name (DejaVu
#               Sans: Greek letters, ±, ×, ≤), for `intrudermd figures` / `make figures`
#               (optional: without it the figures command writes tables and scripts only)
#   report      numpy, pandas and scipy for tools/accuracy, pngquant for the committed figures
#               for the committed figures (tools/collect_results.sh)
#   lint        clang-format 14 and clang-tidy 14 (tools/check_format.sh, tools/check_tidy.sh)
set -euo pipefail
# python3-ase and python3-mdanalysis: the tests read the program's extended-XYZ files with them;
# python3-pandas: the tests read every CSV file with it (tests/python/check_formats.py).
packages=(g++ cmake make libeigen3-dev libgsl-dev librandom123-dev libgtest-dev
          libbenchmark-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev python3 python3-ase python3-mdanalysis
          python3-pandas)
best_effort=0
for group in "$@"; do
  case "$group" in
    --best-effort) best_effort=1 ;;
    figures) packages=(gnuplot-nox fonts-dejavu-core) ;;
    report) packages=(python3-numpy python3-pandas python3-scipy pngquant) ;;
    lint) packages=(clang-format-14 clang-tidy-14) ;;
    *) echo "install_deps: unknown group '$group' (known: figures, report, lint)" >&2; exit 2 ;;
  esac
done
# Cannot install: say so, then fail, or with --best-effort leave the rest to CMake.
give_up() {
  echo "install_deps: $*" >&2
  [ $best_effort -eq 1 ] || exit 1
  echo "install_deps: going on; CMake names any library it does not find (docs/cluster.md)" >&2
  exit 0
}
command -v dpkg-query > /dev/null || give_up "not a Debian system (no dpkg-query): nothing installed; needed: ${packages[*]}"
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  give_up "missing Debian packages: ${missing[*]}; to install them: sudo apt-get install -y ${missing[*]}"
fi
command -v apt-get > /dev/null || give_up "no apt-get to install ${missing[*]}"
echo "install_deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
{ apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2; } \
  || give_up "apt-get could not install ${missing[*]}"
