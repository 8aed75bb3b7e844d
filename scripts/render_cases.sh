#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# One rendering per benchmark shape (doc/benchmarks.md): noisy samples, the local APSS at the
# scale the 50k benchmark found best (t = 9 s on every procedural shape at 0.5 %; not re-tuned
# at this N), and NLPSS with the library defaults. Each point set is shown as the mesh of a
# small-scale local APSS over it (t = 3 s, as scripts/demo.sh; points alone do not show the
# relief), rendered by f3d under xvfb-run; one grid image. Then the facade's close-up
# (doc/fig/bench_facade.png): 50 000 samples at sigma 0.25 % (the benchmark's case), the same
# three point sets (APSS at t = 6 s, its best scale there), cropped to six windows.
#   scripts/render_cases.sh [N]      N samples per shape (default 20000), sigma 0.5 %
# Environment: NLPSS_BUILD_DIR (default build-bench), NLPSS_BENCH_OUT (default bench-output).
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-20000}
BUILD=${NLPSS_BUILD_DIR:-build-bench}
OUT=${NLPSS_BENCH_OUT:-bench-output}/render
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target nlpss nlpss_make_demo_data
mkdir -p "$OUT"
SHAPES="dimpled_sphere bumpy_sphere ridged_torus studded_plane blob"
VIEW="--resolution=600,600 --up=+Z --camera-azimuth-angle=30 --camera-elevation-angle=35 -a"
render() { xvfb-run -a -s '-screen 0 1280x1024x24' f3d $VIEW "$@" >/dev/null 2>&1; }
: >"$OUT/distances.txt"
for s in $SHAPES; do
  echo "== $s"
  "$BUILD/bin/nlpss_make_demo_data" sample "$OUT/$s.noisy.ply" --shape $s --n "$N" --sigma 0.5 --seed 1
  "$BUILD/bin/nlpss" smooth "$OUT/$s.noisy.ply" "$OUT/$s.apss.ply" --local --t0 9x --force --quiet
  "$BUILD/bin/nlpss" smooth "$OUT/$s.noisy.ply" "$OUT/$s.nlpss.ply" --force --quiet
  for m in noisy apss nlpss; do
    "$BUILD/bin/nlpss" reconstruct "$OUT/$s.$m.ply" "$OUT/$s.$m.mesh.ply" --local --t0 3x --seed 1 --force --quiet
    render --output="$OUT/$s.$m.png" "$OUT/$s.$m.mesh.ply"
  done
  "$BUILD/bin/nlpss_make_demo_data" distance "$OUT/$s.noisy.ply" "$OUT/$s.apss.ply" "$OUT/$s.nlpss.ply" --shape $s \
    | sed "s/^/$s /" | tee -a "$OUT/distances.txt"
done
/usr/bin/python3 - "$OUT" "$N" $SHAPES <<'PY'
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.image as mpimg
out, n, shapes = sys.argv[1], sys.argv[2], sys.argv[3:]
rms = {}
for line in open(f"{out}/distances.txt"):
    f = line.split()
    kv = dict(x.split("=") for x in f[2:] if "=" in x)
    rms[(f[0], f[1].split(".")[-2])] = float(kv["rms%"])
cols = [("noisy", "noisy"), ("apss", "local APSS, t = 9 s (best at 50k)"), ("nlpss", "NLPSS defaults")]
fig, ax = plt.subplots(len(shapes), 3, figsize=(10.5, 3.5 * len(shapes)))
for r, s in enumerate(shapes):
    for c, (m, title) in enumerate(cols):
        img = mpimg.imread(f"{out}/{s}.{m}.png")
        h, w = img.shape[:2]
        ax[r][c].imshow(img[int(0.1 * h):int(0.9 * h), int(0.1 * w):int(0.9 * w)])
        ax[r][c].set_title(f"{s}: {title}\nRMS {rms[(s, m)]:.3f} % of diag", fontsize=10)
        ax[r][c].set_axis_off()
fig.suptitle(f"{n} samples, noise 0.5 % of the diagonal; RMS of the samples, shown as APSS (3 s) meshes", fontsize=11)
plt.tight_layout(rect=(0, 0, 1, 0.98))
plt.savefig("doc/fig/bench_renderings.png", dpi=60)
PY
echo "== wrote doc/fig/bench_renderings.png ($OUT/distances.txt)"

# ---- the facade: sharp recessed windows at sigma 0.25 %, close-up on six windows ----
F=facade
"$BUILD/bin/nlpss_make_demo_data" sample "$OUT/$F.noisy.ply" --shape $F --n 50000 --sigma 0.25 --seed 1
"$BUILD/bin/nlpss" smooth "$OUT/$F.noisy.ply" "$OUT/$F.apss.ply" --local --t0 6x --force --quiet
"$BUILD/bin/nlpss" smooth "$OUT/$F.noisy.ply" "$OUT/$F.nlpss.ply" --force --quiet
"$BUILD/bin/nlpss_make_demo_data" distance "$OUT/$F.noisy.ply" "$OUT/$F.apss.ply" "$OUT/$F.nlpss.ply" --shape $F \
  | sed "s/^/$F /" >"$OUT/facade_distances.txt"
# Coloured by the z component of the normal (the window edges and recess walls light up).
FVIEW="--resolution=700,560 --up=+Y --camera-azimuth-angle=25 --camera-elevation-angle=20 -a -s Normals --comp=2 --range=0.8,1 -b"
for m in noisy apss nlpss; do
  # Windows of columns 4-6 and rows 4-5 (x in [6, 12], y in [7.5, 12.5]), a margin around them.
  "$BUILD/bin/nlpss_make_demo_data" crop "$OUT/$F.$m.ply" "$OUT/$F.$m.crop.ply" --box 5.6,7.2,-1,12.4,12.8,1
  "$BUILD/bin/nlpss" reconstruct "$OUT/$F.$m.crop.ply" "$OUT/$F.$m.mesh.ply" --local --t0 3x --seed 1 --force --quiet
  xvfb-run -a -s '-screen 0 1280x1024x24' f3d $FVIEW --output="$OUT/$F.$m.png" "$OUT/$F.$m.mesh.ply" >/dev/null 2>&1
done
/usr/bin/python3 - "$OUT" <<'PY'
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.image as mpimg
out = sys.argv[1]
rms = {}
for line in open(f"{out}/facade_distances.txt"):
    f = line.split()
    kv = dict(x.split("=") for x in f[2:] if "=" in x)
    rms[f[1].split(".")[-2]] = float(kv["rms%"])
cols = [("noisy", "noisy"), ("apss", "local APSS, t = 6 s (its best)"), ("nlpss", "NLPSS defaults")]
fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
for c, (m, title) in enumerate(cols):
    ax[c].imshow(mpimg.imread(f"{out}/facade.{m}.png"))
    ax[c].set_title(f"{title}\nRMS {rms[m]:.4f} % of diag (whole facade)", fontsize=11)
    ax[c].set_axis_off()
fig.suptitle("facade, 50 000 samples, noise 0.25 % of the diagonal: six of its 192 windows "
             "(meshes of a 3 s APSS over each point set, coloured by the normal's z component)", fontsize=11)
plt.tight_layout(rect=(0, 0, 1, 0.95))
plt.savefig("doc/fig/bench_facade.png", dpi=65)
PY
echo "== wrote doc/fig/bench_facade.png ($OUT/facade_distances.txt)"
