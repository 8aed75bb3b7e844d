#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Reproduces the figures of doc/benchmarks.md: accuracy (local APSS scale sweep vs NLPSS paper
# formulation and defaults, on the ground-truth shapes) and throughput (projections per
# second of every model, NLPSS filtering time versus N), then plots them.
#   scripts/bench.sh [--quick]     --quick: 20k samples, fewer cases (under 15 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
QUICK=0
[ "${1:-}" = "--quick" ] && QUICK=1
BUILD=${NLPSS_BUILD_DIR:-build}
OUT=${NLPSS_BENCH_OUT:-bench-output}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target nlpss_accuracy bench_local_models
mkdir -p "$OUT"
if [ $QUICK = 1 ]; then N=20000; SHAPES="dimpled_sphere ridged_torus blob"; SIGMAS="0.5"; SIZES="25000 50000"
else N=50000; SHAPES="dimpled_sphere bumpy_sphere ridged_torus studded_plane blob"; SIGMAS="0.25 0.5 1"; SIZES="25000 50000 100000 173000 413000"; fi

: >"$OUT/accuracy.txt"
for shape in $SHAPES; do
  for sigma in $SIGMAS; do
    echo "== accuracy $shape sigma=$sigma%"
    "$BUILD/bin/nlpss_accuracy" "$shape" "$N" "$sigma" | tee -a "$OUT/accuracy.txt"
    "$BUILD/bin/nlpss_accuracy" "$shape" "$N" "$sigma" apss=0 paper=1 exact=1 | sed 's/NLPSS/NLPSS-paper/' | tail -1 | tee -a "$OUT/accuracy.txt"
  done
done

: >"$OUT/throughput.txt"
for n in $SIZES; do
  echo "== filtering time N=$n"
  /usr/bin/time -f "peak_kib %M" "$BUILD/bin/nlpss_accuracy" dimpled_sphere "$n" 0.5 apss=0 exact_normals=1 2>&1 | grep -E "NLPSS|peak" | sed "s/^/N=$n /" | tee -a "$OUT/throughput.txt"
done
"$BUILD/bin/bench_local_models" --benchmark_filter='BM_project<.*>/(25000|173000)/' --benchmark_min_time=0.2 \
  --benchmark_format=csv >"$OUT/local_models.csv" 2>/dev/null || true

/usr/bin/python3 scripts/plot_bench.py "$OUT"
echo "== wrote $OUT/"
