#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs what is missing (Debian 12, as root), builds in Release with tests, runs ctest.
#   scripts/test.sh              the Release test suite
#   scripts/test.sh --sanitize   also a Debug ASan+UBSan build of the core tests
set -euo pipefail
cd "$(dirname "$0")/.."
SANITIZE=0
for a in "$@"; do
  case "$a" in
    --sanitize) SANITIZE=1 ;;
    -h|--help) sed -n 2,5p "$0"; exit 0 ;;
    *) echo "unknown option $a" >&2; exit 2 ;;
  esac
done

PKGS="cmake g++ make libcgal-dev libeigen3-dev libtbb-dev libboost-dev libnanoflann-dev libgtest-dev libbenchmark-dev ccache"
missing=()
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "scripts/test.sh: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "scripts/test.sh: missing packages (${missing[*]}) and not root: install them with apt-get" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || { echo "scripts/test.sh: apt-get update failed" >&2; exit 1; }
  apt-get install -y -qq "${missing[@]}" >/dev/null || { echo "scripts/test.sh: apt-get install failed" >&2; exit 1; }
fi

JOBS=$(nproc)
BUILD=${NLPSS_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON
cmake --build "$BUILD" -j "$JOBS"
(cd "$BUILD" && ctest --output-on-failure -j "$JOBS")

if [ "$SANITIZE" = 1 ]; then
  SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  cmake -S . -B "$BUILD-sanitize" -DCMAKE_BUILD_TYPE=Debug -DBUILD_TESTING=ON -DNLPSS_BUILD_BENCHMARKS=OFF \
        -DNLPSS_BUILD_EXAMPLES=OFF -DNLPSS_SANITIZE=ON -DCMAKE_CXX_FLAGS="$SAN -O1" \
        -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
  cmake --build "$BUILD-sanitize" -j "$JOBS"
  (cd "$BUILD-sanitize" && ctest --output-on-failure -j "$JOBS" -L core)
fi
