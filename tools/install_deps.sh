#!/usr/bin/env bash
# Installs the Debian packages IntruderMD needs when run as root; otherwise prints the exact
# apt-get line and fails, so that a user never builds against a half-installed toolchain.
# Usage: tools/install_deps.sh [GROUP...]
#   (no group)  the build and test toolchain (what `make test` needs)
#   figures     gnuplot with the pngcairo and svg terminals and the font the scripts name (DejaVu
#               Sans: Greek letters, ±, ×, ≤), for `intrudermd figures` / `make figures`
#               (optional: without it the figures command writes tables and scripts only)
#   report      numpy, pandas and scipy for tools/fig1_drift.py (data/results/REPORT.md)
set -euo pipefail
# python3-ase and python3-mdanalysis: the tests read the program's extended-XYZ files with them;
# python3-pandas: the tests read every CSV file with it (tests/python/check_formats.py).
packages=(g++ cmake make libeigen3-dev libgsl-dev librandom123-dev libgtest-dev
          libbenchmark-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev python3 python3-ase python3-mdanalysis
          python3-pandas)
for group in "$@"; do
  case "$group" in
    figures) packages=(gnuplot-nox fonts-dejavu-core) ;;
    report) packages=(python3-numpy python3-pandas python3-scipy) ;;
    *) echo "install_deps: unknown group '$group' (known: figures, report)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -eq 0 ]; then
  echo "install_deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
else
  echo "install_deps: missing Debian packages; run:" >&2
  echo "  sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
