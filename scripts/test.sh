#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs what is missing (Debian 12, as root), builds in Release with tests, runs ctest.
#   scripts/test.sh              the Release test suite
#   scripts/test.sh --sanitize   then a Debug ASan+UBSan build of the core tests (ctest -L core), in build-sanitize
#   scripts/test.sh --fuzz       then a 60 s libFuzzer run (clang) of reading + filtering, in build-fuzz
#   scripts/test.sh --no-release skip the Release suite (with --sanitize or --fuzz); .ci/run gives --sanitize --fuzz
set -euo pipefail
cd "$(dirname "$0")/.."
SANITIZE=0
FUZZ=0
RELEASE=1
for a in "$@"; do
  case "$a" in
    --sanitize) SANITIZE=1 ;;
    --fuzz) FUZZ=1 ;;
    --no-release) RELEASE=0 ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) echo "unknown option $a" >&2; exit 2 ;;
  esac
done

PKGS="cmake g++ make libcgal-dev libeigen3-dev libtbb-dev libboost-dev libnanoflann-dev libgtest-dev libbenchmark-dev ccache doxygen"
[ "$FUZZ" = 1 ] && PKGS="$PKGS clang-14 libclang-rt-14-dev"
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
if [ "$RELEASE" = 1 ]; then
  SECONDS=0
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON
  cmake --build "$BUILD" -j "$JOBS"
  (cd "$BUILD" && ctest --output-on-failure -j "$JOBS")
  echo "scripts/test.sh: Release suite passed in ${SECONDS} s"
fi

# Only the core tests (small inputs) are built and run, without the accuracy study of the local
# models, the sweeps that check their automatic scale and the merged range scans (minutes under
# the sanitizers, and already run in Release).
if [ "$SANITIZE" = 1 ]; then
  SECONDS=0
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  cmake -S . -B "$BUILD-sanitize" -DCMAKE_BUILD_TYPE=Debug -DBUILD_TESTING=ON -DNLPSS_BUILD_BENCHMARKS=OFF \
        -DNLPSS_BUILD_EXAMPLES=OFF -DNLPSS_SANITIZE=ON -DCMAKE_CXX_FLAGS="$SAN -O1" \
        -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
  cmake --build "$BUILD-sanitize" -j "$JOBS" --target test_local_models test_reliability test_point_set_3
  (cd "$BUILD-sanitize" && ctest --output-on-failure -j "$JOBS" -L core -E '^(AllModels\.DenoiseNoisySphereAndTorus|AllModels\.LocalScaleIsCrossValidated|AllModels\.LocalScaleSecondPassHoldsOnThinParts|BadInput\.MergedRangeScansMoveAtMostT0)$' --no-tests=error)
  echo "scripts/test.sh: sanitizer build and core tests passed in ${SECONDS} s"
fi

# libFuzzer over reading a point set from bytes + a small NLPSS filtering run, seeded with
# the bad-input catalogue (a reader byte, then the file). Inputs it crashes on land in
# $BUILD-fuzz/artifacts/; keep them in test/Non_local_point_set_surface_3/data/bad_input/fuzz/
# (test_reliability replays them) and fix the cause.
if [ "$FUZZ" = 1 ]; then
  SECONDS=0
  FUZZ_TIME=${NLPSS_FUZZ_SECONDS:-60}
  cmake -S . -B "$BUILD-fuzz" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++-14 -DBUILD_TESTING=ON \
        -DNLPSS_BUILD_EXAMPLES=OFF -DNLPSS_BUILD_BENCHMARKS=OFF -DNLPSS_BUILD_FUZZER=ON
  cmake --build "$BUILD-fuzz" -j "$JOBS" --target fuzz_read_and_filter
  CAT=test/Non_local_point_set_surface_3/data/bad_input
  CORPUS="$BUILD-fuzz/corpus"
  mkdir -p "$CORPUS" "$BUILD-fuzz/artifacts"
  for f in "$CAT"/*.ply "$CAT"/*.xyz "$CAT"/*.off; do
    case "$f" in *.ply) b='\000' ;; *.xyz) b='\001' ;; *) b='\002' ;; esac
    { printf "$b"; cat "$f"; } > "$CORPUS/seed_$(basename "$f")"
  done
  [ -d "$CAT/fuzz" ] && find "$CAT/fuzz" -type f ! -name '*.md' -exec cp {} "$CORPUS/" \;
  if ! "$BUILD-fuzz/bin/fuzz_read_and_filter" -max_total_time="$FUZZ_TIME" -max_len=8192 -timeout=20 -rss_limit_mb=2048 \
         -print_final_stats=1 -artifact_prefix="$BUILD-fuzz/artifacts/" "$CORPUS"; then
    echo "scripts/test.sh: the fuzzer found a crash: $(ls "$BUILD-fuzz/artifacts/")" >&2
    echo "  copy it into $CAT/fuzz/ and fix the cause" >&2
    exit 1
  fi
  echo "scripts/test.sh: fuzzing (${FUZZ_TIME} s, build included) passed in ${SECONDS} s"
fi
