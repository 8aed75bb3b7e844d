#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Reproduces the figures of doc/benchmarks.md: accuracy against the true surface of NLPSS and
# of the local models / CGAL smoothers at their best swept parameters (nlpss_accuracy, one
# invocation per case), NLPSS throughput versus N with 1 and 2 threads and peak memory, then
# the plots (scripts/plot_bench.py).
#   scripts/bench.sh [--quick] [--large] [--resume] [--no-render] [--speed]
#     --quick  20k samples, 4 cases, 5 methods + NLPSS (2 t0) (under 15 minutes on 2 cores)
#     --large  adds the paper's 173k and 413k sizes to the throughput runs (about 30 minutes more)
#     --resume continue an interrupted run in the same output directory: skips the throughput
#              rows already in throughput.csv and the accuracy cases listed in cases_done.txt
#     --no-render  no renderings at the end (scripts/render_cases.sh builds the driver, meshes 15 sets)
#     --speed  only the throughput and meshing tables (no accuracy cases, plots or renderings;
#              with --large about 15 minutes on the idle 2-core machine)
# Environment: NLPSS_BUILD_DIR (default build-bench), NLPSS_BENCH_OUT (default bench-output),
# NLPSS_DATA (default ../shared/data).
set -euo pipefail
cd "$(dirname "$0")/.."
QUICK=0; LARGE=0; RESUME=0; RENDER=1; SPEED=0
for a in "$@"; do
  case "$a" in
    --quick) QUICK=1 ;;
    --large) LARGE=1 ;;
    --resume) RESUME=1 ;;
    --no-render) RENDER=0 ;;
    --speed) SPEED=1 ;;
    *) echo "usage: $0 [--quick] [--large] [--resume] [--no-render] [--speed]" >&2; exit 2 ;;
  esac
done
BUILD=${NLPSS_BUILD_DIR:-build-bench}
OUT=${NLPSS_BENCH_OUT:-bench-output}
DATA=${NLPSS_DATA:-../shared/data}
# PCL (Debian libpcl-dev, about 450 packages with VTK) is an optional baseline: not installed here.
HAVE_PCL=1
[ -f /usr/include/pcl-1.13/pcl/surface/mls.h ] || ls /usr/include/pcl-*/pcl/surface/mls.h >/dev/null 2>&1 || HAVE_PCL=0
[ $HAVE_PCL = 1 ] || echo "bench.sh: PCL not found, the PCL MLS baseline is skipped (apt-get install libpcl-dev to add it)"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target nlpss_accuracy bench_reconstruction $([ $HAVE_PCL = 1 ] && echo nlpss_accuracy_pcl)
# nlpss_accuracy is built for this machine like the driver; the PCL baseline needs a generic
# build (benchmark/.../CMakeLists.txt): its method runs in nlpss_accuracy_pcl.
ACC="$BUILD/bin/nlpss_accuracy"
ACC_PCL="$BUILD/bin/nlpss_accuracy_pcl"
REC="$BUILD/bin/bench_reconstruction"
mkdir -p "$OUT"
[ $RESUME = 1 ] || : >"$OUT/run_info.txt"
T_START=$(date +%s)
{
  [ $RESUME = 1 ] && echo "resumed:"
  echo "commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- include test/Non_local_point_set_surface_3/include benchmark/Non_local_point_set_surface_3/nlpss_accuracy.cpp || echo ' (with local changes)')"
  echo "started $(date -u '+%Y-%m-%d %H:%M UTC') mode $([ $QUICK = 1 ] && echo quick || echo full)$([ $LARGE = 1 ] && echo ' large')$([ $SPEED = 1 ] && echo ' speed')"
  echo "cpus $(nproc), load $(cut -d' ' -f1-3 /proc/loadavg)"
} >>"$OUT/run_info.txt"

MESHES="stanford_bunny/reconstruction/bun_zipper.ply cgal/meshes/elephant.off cgal/meshes/fandisk.off"
if [ $QUICK = 1 ]; then
  N=20000
  LOCAL="methods=nlpss,nlbest,apss,apss_auto,rimls,jet,twostep,pcl scales=4,6,9 jet_k=24,48 two_scales=2,4 pcl_r=4,9 nl_t0=9,15"
  WITH_PAPER="$LOCAL"
  WITH_NLBEST="$LOCAL"
  # case list: "shape sigma [paper|nlbest|fine] extra-keys" (paper: with the paper formulation
  # and the NLPSS t0 sweep; nlbest: with the sweep; fine: local scales from 2 s)
  CASES=("dimpled_sphere 0.5" "blob 0.5" "dimpled_sphere 0.5 density=10" "mesh:$DATA/cgal/meshes/fandisk.off 0.5")
  THREADS_SIZES=("2 10000" "2 20000" "1 10000" "2 10000 exact")
  MESH_SIZES=(20000)
else
  N=50000
  # Equal-effort sweeps: 4 scales per local model, for the two-step baseline, PCL's MLS and
  # NLPSS's t0 (nlbest, the defaults' t0 = 22 s among them); jet 3 k x 2 iterations,
  # bilateral 3 k x 3.
  LOCAL="methods=nlpss,spss,imls,apss,apss_auto,rimls,hpss,jet,bilateral,twostep,pcl scales=4,6,9,14"
  WITH_NLBEST="${LOCAL/methods=nlpss,/methods=nlpss,nlbest,}"
  WITH_PAPER="${LOCAL/methods=nlpss,/methods=nlpss,nlbest,paper,}"
  # Every shape at the three sigmas, then non-uniform sampling (10:1) of the procedural shapes
  # at 0.5 %: 29 cases. The paper formulation and the NLPSS t0 sweep only where they are
  # marked (0.5 % uniform): the sweep's three extra NLPSS runs double a case's time (about 4.5
  # minutes instead of 2.3 on the idle 2-core machine).
  SHAPES="dimpled_sphere bumpy_sphere ridged_torus studded_plane blob"
  for m in $MESHES; do SHAPES+=" mesh:$DATA/$m"; done
  CASES=()
  for s in $SHAPES; do CASES+=("$s 0.5 paper"); done
  for sigma in 1 0.25; do for s in $SHAPES; do CASES+=("$s $sigma"); done; done
  for s in dimpled_sphere bumpy_sphere ridged_torus studded_plane blob; do CASES+=("$s 0.5 density=10"); done
  # Clean and sharp input (issue 13): noise-free and laser-scan noise levels on the relief
  # shapes, fandisk and the facade, with the local sweeps down to t = 2 s; the facade at the
  # other noise levels and non-uniform.
  FANDISK="mesh:$DATA/cgal/meshes/fandisk.off"
  for sigma in 0 0.05 0.1; do
    for s in dimpled_sphere bumpy_sphere ridged_torus studded_plane $FANDISK facade; do CASES+=("$s $sigma fine"); done
  done
  CASES+=("facade 0.5 paper" "facade 1" "facade 0.25" "facade 0.5 density=10")
  # "threads N [exact]": exact = the exact sum over all samples (O(N^2)), the others indexed.
  THREADS_SIZES=("2 25000" "2 50000" "2 100000" "1 25000" "1 50000" "2 25000 exact" "2 50000 exact")
  MESH_SIZES=(25000 50000 100000)
fi
if [ $LARGE = 1 ]; then THREADS_SIZES+=("2 173000" "2 413000"); MESH_SIZES+=(173000 413000); fi

# ---- throughput (before accuracy, whose last cases are the least important): whole-set NLPSS
# filtering (defaults and exact sums), local APSS at t1 = 3 s and t0 = 15 s: time, the peak
# memory of the run (nlpss_accuracy's `# peak_kib` lines: without the ground truth) and the
# RMS of the filtered samples to the truth (absolute) and the bounding box diagonal ----
TP_CSV="$OUT/throughput.csv"
# On --resume, sizes already in throughput.csv are skipped (so --resume --large adds the large ones).
if [ $RESUME = 0 ] || [ ! -s "$TP_CSV" ]; then
  echo "method,threads,N,build_s,sum_s,total_s,projections_per_s,peak_kib,sample_rms,bbox_diagonal" >"$TP_CSV"; fi
for ts in "${THREADS_SIZES[@]+"${THREADS_SIZES[@]}"}"; do
  read -r th n variant <<<"$ts"
  method=nlpss; keys=""
  if [ "${variant:-}" = exact ]; then method=nlpss_exact; keys="exact=1"; fi
  if grep -q "^$method,$th,$n," "$TP_CSV"; then echo "== throughput $method N=$n threads=$th: done already"; continue; fi
  echo "== throughput $method N=$n threads=$th ($(date -u +%H:%M:%S))"
  "$ACC" dimpled_sphere "$n" 0.5 methods=nlpss $keys threads="$th" >"$OUT/tp.tmp"
  # params column: build=B;sum=S, seconds column: total
  awk -F, -v m="$method" -v th="$th" -v n="$n" '/^# .*bbox diagonal/ { sub(/.*bbox diagonal /, "", $1); diag = $1 }
      $1=="# peak_kib" && $2=="nlpss" { peak = $4 }
      $2=="nlpss" && $3=="best" { split($4, a, /[=;]/); row = sprintf("%s,%s,%s,%s,%s,%s,%.1f", m, th, n, a[2], a[4], $8, n / $8); rms = $5 }
      END { printf "%s,%s,%s,%s\n", row, peak, rms, diag }' "$OUT/tp.tmp" | tee -a "$TP_CSV"
  [ $method = nlpss ] || continue
  "$ACC" dimpled_sphere "$n" 0.5 methods=apss scales=3,15 threads="$th" >"$OUT/tp.tmp"
  awk -F, -v th="$th" -v n="$n" '/^# .*bbox diagonal/ { sub(/.*bbox diagonal /, "", $1); diag = $1 }
      $2=="apss" && $3=="sweep" { sub(/t=/, "", $4); row[$4] = sprintf("apss_t%s,%s,%s,,%s,%s,%.1f", $4, th, n, $8, $8, n / $8); rms[$4] = $5 }
      $1=="# peak_kib" && $2=="apss" { sub(/t=/, "", $3); peak[$3] = $4 }
      END { for (t in row) printf "%s,%s,%s,%s\n", row[t], peak[t], rms[t], diag }' "$OUT/tp.tmp" | sort -t, -k1,1V | tee -a "$TP_CSV"
done
rm -f "$OUT/tp.tmp"

# ---- meshing: Poisson (CGAL's defaults) on the raw points, NLPSS as `nlpss reconstruct` meshes it
# (Mesh_3, interpolated evaluation, default criteria), and the Poisson pipelines: Poisson on the
# points filtered by NLPSS (`nlpss reconstruct --mesher poisson`) or by APSS at its
# cross-validated scale (build_s: the filtering); mesh RMS over 50 000 points on the faces ----
MESH_CSV="$OUT/meshing.csv"
if [ $RESUME = 0 ] || [ ! -s "$MESH_CSV" ]; then
  echo "method,N,build_s,mesh_s,total_s,vertices,face_rms_pc,filtered_rms_pc,us_per_eval_1thread,peak_kib" >"$MESH_CSV"; fi
for n in "${MESH_SIZES[@]}"; do
  for model in poisson nlpss nlpss_poisson apss_poisson; do
    if grep -q "^$model,$n," "$MESH_CSV"; then echo "== meshing $model N=$n: done already"; continue; fi
    echo "== meshing $model N=$n ($(date -u +%H:%M:%S))"
    /usr/bin/time -f "%M" -o "$OUT/time.tmp" "$REC" "$n" shape=dimpled_sphere model=$model eval=interpolated mesher=m3 >"$OUT/mesh.tmp"
    peak=$(tail -1 "$OUT/time.tmp")
    awk -v m=$model -v n="$n" -v peak="$peak" '{ for (i = 1; i < NF; i++) v[$i] = $(i + 1) } END {
        if (m ~ /poisson/) printf "%s,%s,%s,,%s,%s,%s,%s,,%s\n", m, n, v["filter_s"], v["total_s"], v["vertices"], v["face_rms_pc"],
                                  v["filtered_rms_pc"], peak
        else printf "%s,%s,%s,%s,%.2f,%s,%s,%s,%.2f,%s\n", m, n, v["build_s"], v["mesh_s"], v["build_s"] + v["mesh_s"],
                    v["vertices"], v["face_rms_pc"], v["filtered_rms_pc"], 1e6 / v["evals_per_s_1thread"], peak }' \
      "$OUT/mesh.tmp" | tee -a "$MESH_CSV"
  done
done
rm -f "$OUT/time.tmp" "$OUT/mesh.tmp"
if [ $SPEED = 1 ]; then
  echo "wall $(( $(date +%s) - T_START )) s, finished $(date -u '+%H:%M UTC')" >>"$OUT/run_info.txt"
  cat "$OUT/run_info.txt"
  echo "== wrote $OUT/throughput.csv and $OUT/meshing.csv"
  exit 0
fi

# ---- accuracy ----
ACC_CSV="$OUT/accuracy.csv"
if [ $RESUME = 0 ]; then
  echo "case,method,role,params,rms,p95,normal_deg,seconds,rms_edges,bbox_diagonal" >"$ACC_CSV"
  : >"$OUT/accuracy.log"; : >"$OUT/cases_done.txt"
fi
touch "$OUT/cases_done.txt"
for c in "${CASES[@]}"; do
  if grep -qxF "$c" "$OUT/cases_done.txt"; then echo "== done already: $c"; continue; fi
  read -r shape sigma extra <<<"$c"
  keys="$LOCAL"
  case "${extra:-}" in
    paper*) keys="$WITH_PAPER"; extra="${extra#paper}" ;;
    nlbest*) keys="$WITH_NLBEST"; extra="${extra#nlbest}" ;;
    fine*) keys="${LOCAL/scales=4,6,9,14/scales=2,3,4,6,9,14}"; extra="${extra#fine}" ;;
  esac
  echo "== accuracy $shape sigma=$sigma% ${extra:-} ($(date -u +%H:%M:%S))"
  rc=0
  native_keys="$keys"
  if [[ " $keys" == *" methods="*pcl* ]] && [ -x "$ACC_PCL" ]; then
    native_keys=$(sed -E 's/(methods=[^ ]*),pcl/\1/' <<<"$keys")
  fi
  "$ACC" "$shape" "$N" "$sigma" $native_keys ${extra:-} >"$OUT/case.tmp" 2>>"$OUT/accuracy.log" || rc=$?
  if [ $rc = 3 ]; then echo "   skipped (missing file)"; continue; fi
  [ $rc = 0 ] || { echo "nlpss_accuracy failed ($rc) on $c" >&2; exit 1; }
  if [ "$native_keys" != "$keys" ]; then  # the PCL rows, without the input row again
    "$ACC_PCL" "$shape" "$N" "$sigma" $(sed -E 's/methods=[^ ]*/methods=pcl/' <<<"$keys") ${extra:-} >"$OUT/pcl.tmp" 2>>"$OUT/accuracy.log" ||
      { echo "nlpss_accuracy_pcl failed on $c" >&2; exit 1; }
    grep -v -e '^#' -e '^case,' -e ',input,' "$OUT/pcl.tmp" >>"$OUT/case.tmp"
  fi
  cat "$OUT/case.tmp" >>"$OUT/accuracy.log"
  diagonal=$(sed -n 's/^# .*bbox diagonal \([0-9.e+-]*\),.*/\1/p' "$OUT/case.tmp" | head -1)
  grep -v -e '^#' -e '^case,' "$OUT/case.tmp" | sed "s/\$/,$diagonal/" >>"$ACC_CSV"
  grep ',best,' "$OUT/case.tmp" | cut -d, -f2,4,5 | tr '\n' ' '; echo
  echo "$c" >>"$OUT/cases_done.txt"
done
rm -f "$OUT/case.tmp" "$OUT/pcl.tmp"

echo "wall $(( $(date +%s) - T_START )) s, finished $(date -u '+%H:%M UTC')" >>"$OUT/run_info.txt"
/usr/bin/python3 scripts/plot_bench.py "$OUT"
# One rendering per shape (doc/fig/bench_renderings.png).
[ $RENDER = 0 ] || NLPSS_BUILD_DIR="$BUILD" NLPSS_BENCH_OUT="$OUT" scripts/render_cases.sh $([ $QUICK = 1 ] && echo 10000 || echo 20000)
cat "$OUT/run_info.txt"
echo "== wrote $OUT/"
