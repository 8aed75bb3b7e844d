#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The demo (Debian 12, as root): installs what is missing, builds the nlpss driver in Release,
# makes a noisy point set of a self-similar shape (procedural, no download: a torus with 36
# identical ridges, noise 0.25 % of the diagonal), smooths it with the local APSS at its best
# scale of a sweep, at its cross-validated scale and with NLPSS, meshes the results, renders
# them whole and in close-up and writes demo-output/ (point sets, meshes, PNGs, report.md with
# the distances to the true surface).
#   scripts/demo.sh            NLPSS_DEMO_N=20000 samples by default
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
case "${1:-}" in -h|--help) sed -n 2,7p "$0"; exit 0 ;; "") ;; *) echo "unknown option $1" >&2; exit 2 ;; esac

PKGS="cmake g++ make libcgal-dev libeigen3-dev libtbb-dev libboost-dev libnanoflann-dev ccache f3d xvfb xauth libgl1-mesa-dri python3 python3-matplotlib"
missing=()
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "scripts/demo.sh: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "scripts/demo.sh: missing packages (${missing[*]}) and not root: install them with apt-get" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || { echo "scripts/demo.sh: apt-get update failed" >&2; exit 1; }
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null || { echo "scripts/demo.sh: apt-get install failed" >&2; exit 1; }
fi

T_START=$(date +%s)
BUILD=${NLPSS_DEMO_BUILD_DIR:-build-demo}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DNLPSS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target nlpss nlpss_make_demo_data
T_BUILT=$(date +%s)
NLPSS="$ROOT/$BUILD/bin/nlpss"
DATA="$ROOT/$BUILD/bin/nlpss_make_demo_data"

OUT=demo-output
mkdir -p "$OUT"
cd "$OUT"
rm -f ./*.ply ./*.off ./*.png report.md distances.txt
N=${NLPSS_DEMO_N:-20000}
SHAPE=ridged_torus
SIGMA=0.25
SEED=1
MESH_T=3x   # the thin APSS that meshes each point set (same for all, for a fair comparison)
SWEEP="2 3 4 6 8 10"
# The close-up: the outer side of the tube around +x (four of the 36 ridges).
CROP=0.75,-0.55,-0.6,1.6,0.55,0.6

run() { local name=$1; shift; local a; a=$(date +%s%N); "$@"; local b; b=$(date +%s%N); echo "$name $(( (b - a) / 1000000 ))" >>timings.txt; }
: >timings.txt
rms_of() { "$DATA" distance "$1" --shape $SHAPE --seed $SEED | awk '{ for (i = 3; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == "rms") print kv[2] } }'; }

echo "== data: $N samples of $SHAPE, Gaussian noise sigma = $SIGMA% of the bbox diagonal, jet normals"
run data "$DATA" sample noisy.ply --shape $SHAPE --n "$N" --sigma $SIGMA --seed $SEED
"$DATA" truth truth.off --shape $SHAPE
"$DATA" sample truth.ply --shape $SHAPE --n "$N" --sigma 0 --seed $SEED   # noise-free, for the close-up
echo "== info"
"$NLPSS" info noisy.ply --quiet | tee info.txt
echo "== local APSS smoothing: a scale sweep, the best one against the truth is kept (the best a user could tune)"
BEST_T=""; BEST_RMS=""
for t in $SWEEP; do
  run "apss_smooth_$t" "$NLPSS" smooth noisy.ply "apss_$t.ply" --local --t0 ${t}x --force --quiet
  r=$(rms_of "apss_$t.ply")
  echo "   APSS t = ${t} s: RMS $r"
  if [ -z "$BEST_RMS" ] || awk -v a="$r" -v b="$BEST_RMS" 'BEGIN { exit !(a < b) }'; then BEST_T=$t; BEST_RMS=$r; fi
done
cp "apss_$BEST_T.ply" apss.ply
awk -v t="$BEST_T" '$1 == "apss_smooth_" t { print "apss_smooth", $2 }' timings.txt >>timings.txt
echo "   best local APSS: t = $BEST_T s"
echo "== local APSS at its cross-validated scale (no ground truth: what a user gets without a sweep)"
run apss_auto "$NLPSS" smooth noisy.ply apss_auto.ply --local --force --quiet
echo "== NLPSS smoothing (APSS base, library defaults)"
run nlpss_smooth "$NLPSS" smooth noisy.ply nlpss.ply --force
echo "== meshes (APSS at $MESH_T over each point set, Mesh_3): whole, and over the close-up's samples"
for f in noisy apss nlpss; do
  run "${f}_mesh" "$NLPSS" reconstruct "$f.ply" "${f}_mesh.ply" --local --t0 $MESH_T --seed $SEED --force
done
for f in truth noisy apss nlpss; do
  "$DATA" crop "$f.ply" "$f.crop.ply" --box $CROP
  "$NLPSS" reconstruct "$f.crop.ply" "${f}_close.ply" --local --t0 $MESH_T --seed $SEED --force --quiet
done
echo "== distances to the true surface"
"$DATA" distance noisy.ply apss.ply apss_auto.ply nlpss.ply noisy_mesh.ply apss_mesh.ply nlpss_mesh.ply \
  noisy.crop.ply apss.crop.ply nlpss.crop.ply --shape $SHAPE --seed $SEED | tee distances.txt

echo "== renders (f3d under xvfb-run)"
VIEW="--resolution=700,700 --up=+Z --camera-azimuth-angle=30 --camera-elevation-angle=25 -a"
CLOSE="--resolution=700,700 --camera-position=3.4,-1.2,1.3 --camera-focal-point=1.2,0,0 --camera-view-up=0,0,1 --camera-view-angle=22"
render() { xvfb-run -a -s '-screen 0 1280x1024x24' f3d "$@" >/dev/null 2>&1; }
render $VIEW --output=truth.png truth.off
for f in noisy apss nlpss; do render $VIEW --output="${f}_mesh.png" "${f}_mesh.ply"; done
for f in truth noisy apss nlpss; do render $CLOSE --output="${f}_close.png" "${f}_close.ply"; done
/usr/bin/python3 - "$BEST_T" "$N" <<'PY'
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.image as mpimg
best_t, n = sys.argv[1], int(sys.argv[2])
d = {}
for line in open("distances.txt"):
    f = line.split()
    kv = dict(x.split("=") for x in f[2:])
    d[f[0]] = float(kv["rms%"])
cols = [("truth", "true surface", None, None),
        ("noisy", "noisy input", "noisy.ply", "noisy.crop.ply"),
        ("apss", "local APSS at its best scale (t = %s s)" % best_t, "apss.ply", "apss.crop.ply"),
        ("nlpss", "NLPSS (library defaults)", "nlpss.ply", "nlpss.crop.ply")]
fig, ax = plt.subplots(2, 4, figsize=(16, 8.4))
for c, (m, title, whole, crop) in enumerate(cols):
    top = mpimg.imread("truth.png" if m == "truth" else m + "_mesh.png")
    h, w = top.shape[:2]
    ax[0, c].imshow(top[int(0.2 * h):int(0.8 * h), int(0.05 * w):int(0.95 * w)])
    ax[0, c].set_title(title + ("" if whole is None else "\nRMS %.3f %% of the diagonal" % d[whole]), fontsize=12)
    ax[1, c].imshow(mpimg.imread(m + "_close.png"))
    ax[1, c].set_title("close-up" + ("" if crop is None else ": RMS %.3f %% there" % d[crop]), fontsize=11)
    for r in range(2):
        ax[r, c].set_axis_off()
fig.suptitle("ridged torus (36 identical ridges), %s samples, noise 0.25 %% of the diagonal: the samples' RMS distance to the "
             "true surface;\nrenderings: meshes of a 3 s APSS over each point set (the close-up of the truth: over noise-free samples)"
             % "{:,}".format(n).replace(",", " "), fontsize=12)
plt.tight_layout(rect=(0, 0, 1, 0.93))
plt.savefig("demo.png", dpi=70)
PY

T_END=$(date +%s)
ms() { awk -v k="$1" '$1 == k { printf "%.1f", $2 / 1000 }' timings.txt; }
row() { awk -v f="$1" '$1 == f { for (i = 3; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] } printf "%.5f | %.5f | %.4f | %.4f", v["rms"], v["p95"], v["rms%"], v["p95%"] }' distances.txt; }
rmsv() { awk -v f="$1" '$1 == f { for (i = 3; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == "rms") print kv[2] } }' distances.txt; }
RATIO=$(awk -v a="$(rmsv nlpss.ply)" -v b="$(rmsv apss.ply)" 'BEGIN { printf "%.2f", a / b }')
RATIO_AUTO=$(awk -v a="$(rmsv nlpss.ply)" -v b="$(rmsv apss_auto.ply)" 'BEGIN { printf "%.2f", a / b }')
{
  echo "# NLPSS demo"
  echo
  echo "$N samples of \`$SHAPE\` (a torus of radii 1 and 0.4 whose tube carries 36 identical ridges"
  echo "of height 0.025), Gaussian noise of standard deviation $SIGMA% of the bounding-box diagonal on"
  echo "every coordinate, seed $SEED, jet normals (18 neighbours, oriented by the truth). Distances to the true surface (AABB tree on the"
  echo "procedural mesh); for meshes, over 50000 points sampled on the faces. The close-up is the"
  echo "outer side of the tube around +x (box $CROP)."
  echo
  echo "| | RMS | 95th pct | RMS (% diag) | 95th pct (% diag) | time (s) |"
  echo "|---|---|---|---|---|---|"
  echo "| noisy input | $(row noisy.ply) | |"
  echo "| local APSS at its best scale (t = $BEST_T s of {${SWEEP// /, }} s, chosen against the truth) | $(row apss.ply) | $(ms apss_smooth) |"
  echo "| local APSS at its cross-validated scale (\`nlpss smooth --local\`) | $(row apss_auto.ply) | $(ms apss_auto) |"
  echo "| NLPSS smoothing (library defaults) | $(row nlpss.ply) | $(ms nlpss_smooth) |"
  echo "| mesh of the noisy samples (APSS $MESH_T) | $(row noisy_mesh.ply) | $(ms noisy_mesh) |"
  echo "| mesh of the best-APSS samples (APSS $MESH_T) | $(row apss_mesh.ply) | $(ms apss_mesh) |"
  echo "| mesh of the NLPSS samples (APSS $MESH_T) | $(row nlpss_mesh.ply) | $(ms nlpss_mesh) |"
  echo "| close-up: noisy samples | $(row noisy.crop.ply) | |"
  echo "| close-up: best-APSS samples | $(row apss.crop.ply) | |"
  echo "| close-up: NLPSS samples | $(row nlpss.crop.ply) | |"
  echo
  echo "NLPSS / best-tuned local APSS: ${RATIO}x the RMS; NLPSS / cross-validated local APSS: ${RATIO_AUTO}x."
  echo
  echo "![demo](demo.png)"
  echo
  echo "Parameters (\`nlpss info noisy.ply\`):"
  echo
  echo '```'
  cat info.txt
  echo '```'
  echo
  echo "Build $((T_BUILT - T_START)) s, run $((T_END - T_BUILT)) s on $(nproc) cores."
  echo "Files: noisy.ply, apss_*.ply, apss.ply, apss_auto.ply, nlpss.ply, truth.ply (point sets),"
  echo "*.crop.ply (the close-up's samples), *_mesh.ply and *_close.ply (meshes), truth.off, *.png"
  echo "(renders), demo.png (side by side)."
} >report.md
echo "== wrote $OUT/report.md"
cat report.md
