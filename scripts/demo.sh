#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The demo (Debian 12, as root): installs what is missing, builds the nlpss driver in Release,
# makes a noisy point set of a self-similar shape (procedural, no download), smooths it with
# local APSS and with NLPSS, meshes the results, renders them and writes demo-output/
# (point sets, meshes, PNGs, report.md with the distances to the true surface).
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
SHAPE=bumpy_sphere
SIGMA=0.5
SEED=1
MESH_T=3x   # the thin APSS that meshes each point set (same for all, for a fair comparison)

run() { local name=$1; shift; local a; a=$(date +%s%N); "$@"; local b; b=$(date +%s%N); echo "$name $(( (b - a) / 1000000 ))" >>timings.txt; }
: >timings.txt

echo "== data: $N samples of $SHAPE, Gaussian noise sigma = $SIGMA% of the bbox diagonal, jet normals"
run data "$DATA" sample noisy.ply --shape $SHAPE --n "$N" --sigma $SIGMA --seed $SEED
"$DATA" truth truth.off --shape $SHAPE
echo "== info"
"$NLPSS" info noisy.ply --quiet | tee info.txt
echo "== local APSS smoothing: scale sweep, the best one is kept (a fair baseline)"
BEST_T=""; BEST_RMS=""
for t in 4 6 8 10 15; do
  run "apss_smooth_$t" "$NLPSS" smooth noisy.ply "apss_$t.ply" --local --t0 ${t}x --force --quiet
  r=$("$DATA" distance "apss_$t.ply" --shape $SHAPE --seed $SEED | awk '{ for (i = 3; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == "rms") print kv[2] } }')
  echo "   APSS t = ${t} s: RMS $r"
  if [ -z "$BEST_RMS" ] || awk -v a="$r" -v b="$BEST_RMS" 'BEGIN { exit !(a < b) }'; then BEST_T=$t; BEST_RMS=$r; fi
done
cp "apss_$BEST_T.ply" apss.ply
awk -v t="$BEST_T" '$1 == "apss_smooth_" t { print "apss_smooth", $2 }' timings.txt >>timings.txt
echo "   best local APSS: t = $BEST_T s"
echo "== NLPSS smoothing (APSS base, library defaults)"
run nlpss_smooth "$NLPSS" smooth noisy.ply nlpss.ply --force
echo "== meshes (APSS at $MESH_T over each point set, Mesh_3)"
for f in noisy apss nlpss; do
  run "${f}_mesh" "$NLPSS" reconstruct "$f.ply" "${f}_mesh.ply" --local --t0 $MESH_T --seed $SEED --force
done
echo "== distances to the true surface"
"$DATA" distance noisy.ply apss.ply nlpss.ply noisy_mesh.ply apss_mesh.ply nlpss_mesh.ply --shape $SHAPE --seed $SEED | tee distances.txt

echo "== renders (f3d under xvfb-run)"
VIEW="--resolution=700,700 --up=+Z --camera-azimuth-angle=30 --camera-elevation-angle=25 -a"
render() { xvfb-run -a -s '-screen 0 1280x1024x24' f3d $VIEW "$@" >/dev/null 2>&1; }
render --output=truth.png truth.off
for f in noisy apss nlpss; do
  render --output="${f}_mesh.png" "${f}_mesh.ply"
  render -o --point-size=2 --output="${f}_points.png" "$f.ply"
done
/usr/bin/python3 - <<'EOF'
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.image as mpimg
d = {}
for line in open("distances.txt"):
    f = line.split()
    kv = dict(x.split("=") for x in f[2:])
    d[f[0]] = float(kv["rms%"])
panels = [("truth.png", "true surface"),
          ("noisy_mesh.png", "noisy: RMS %.3f%%" % d["noisy.ply"]),
          ("apss_mesh.png", "best local APSS: RMS %.3f%%" % d["apss.ply"]),
          ("nlpss_mesh.png", "NLPSS: RMS %.3f%%" % d["nlpss.ply"])]
fig, ax = plt.subplots(1, 4, figsize=(16, 4.4))
for a, (f, t) in zip(ax, panels):
    img = mpimg.imread(f)
    h, w = img.shape[:2]
    a.imshow(img[int(0.12 * h):int(0.88 * h), int(0.12 * w):int(0.88 * w)])
    a.set_title(t, fontsize=13)
    a.set_axis_off()
fig.suptitle("bumpy sphere, 120 identical bumps, noise 0.5% of the diagonal: RMS distance of the samples to the true surface (% of the diagonal)", fontsize=11)
plt.tight_layout(rect=(0, 0, 1, 0.93))
plt.savefig("demo.png", dpi=80)
EOF

T_END=$(date +%s)
ms() { awk -v k="$1" '$1 == k { printf "%.1f", $2 / 1000 }' timings.txt; }
row() { awk -v f="$1" '$1 == f { for (i = 3; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] } printf "%.4f | %.4f | %.3f | %.3f", v["rms"], v["p95"], v["rms%"], v["p95%"] }' distances.txt; }
{
  echo "# NLPSS demo"
  echo
  echo "$N samples of \`$SHAPE\` (a sphere with 120 identical Gaussian bumps), Gaussian noise of"
  echo "standard deviation $SIGMA% of the bounding-box diagonal on every coordinate, seed $SEED, normals"
  echo "jet-estimated from the noisy samples. Distances to the true surface (AABB tree on the"
  echo "procedural mesh); for meshes, over 50000 points sampled on the faces."
  echo
  echo "| | RMS | 95th pct | RMS (% diag) | 95th pct (% diag) | time (s) |"
  echo "|---|---|---|---|---|---|"
  echo "| noisy input | $(row noisy.ply) | |"
  echo "| best local APSS smoothing (t = $BEST_T s of 4, 6, 8, 10, 15 s) | $(row apss.ply) | $(ms apss_smooth) |"
  echo "| NLPSS smoothing (defaults) | $(row nlpss.ply) | $(ms nlpss_smooth) |"
  echo "| mesh of the noisy samples (APSS $MESH_T) | $(row noisy_mesh.ply) | $(ms noisy_mesh) |"
  echo "| mesh of the APSS samples (APSS $MESH_T) | $(row apss_mesh.ply) | $(ms apss_mesh) |"
  echo "| mesh of the NLPSS samples (APSS $MESH_T) | $(row nlpss_mesh.ply) | $(ms nlpss_mesh) |"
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
  echo "Files: noisy.ply, apss.ply, nlpss.ply (point sets), *_mesh.ply (meshes), truth.off,"
  echo "*_points.png and *_mesh.png (renders), demo.png (side by side)."
} >report.md
echo "== wrote $OUT/report.md"
cat report.md
