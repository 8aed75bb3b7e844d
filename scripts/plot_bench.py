# SPDX-License-Identifier: GPL-3.0-or-later
"""Plots and Markdown tables of scripts/bench.sh.

Reads OUT/accuracy.csv and OUT/throughput.csv, writes OUT/bench_*.png and OUT/tables.md
(the tables of doc/benchmarks.md). Errors are given in % of the bbox diagonal.
"best local" is the best, by RMS, of every local method of the case (local PSS models, CGAL's
smoothers, PCL's MLS), each at its best swept setting; the two-step baseline (non-local point
denoising, then APSS) is reported beside them, not among them.
"""
import csv
import os
import sys
from collections import OrderedDict, defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1]
NL = ["nlpss", "nlbest", "paper"]
LOCAL = ["spss", "imls", "apss", "rimls", "hpss", "jet", "bilateral", "pcl"]
TWO = ["twostep"]
LABEL = {"nlpss": "NLPSS defaults", "nlbest": "NLPSS best t0", "paper": "NLPSS paper formulation", "spss": "SPSS", "imls": "IMLS",
         "apss": "APSS", "rimls": "RIMLS", "hpss": "HPSS", "jet": "CGAL jet", "bilateral": "CGAL bilateral",
         "pcl": "PCL MLS", "twostep": "two-step (NL denoising + APSS)"}
STYLE = {"nlpss": ("k", "o", "-"), "nlbest": ("0.25", "o", ":"), "paper": ("0.45", "s", "--"), "spss": ("C0", "^", ":"), "imls": ("C1", "v", ":"),
         "apss": ("C2", "D", "-"), "rimls": ("C3", "x", ":"), "hpss": ("C4", "+", ":"), "jet": ("C5", "<", "-."),
         "bilateral": ("C6", ">", "-."), "pcl": ("C7", "*", "-."), "twostep": ("C8", "P", "--")}

# ---- accuracy ----
cases = OrderedDict()  # case -> {"diag", "input": row, method: best row}
sweeps = defaultdict(list)
acc_path = f"{out}/accuracy.csv"
if os.path.exists(acc_path):
    for r in csv.DictReader(open(acc_path)):
        c = cases.setdefault(r["case"], {"diag": float(r["bbox_diagonal"])})
        for k in ("rms", "p95", "normal_deg", "seconds"):
            r[k] = float(r[k])
        if r["role"] == "input":
            c["input"] = r
        elif r["role"] in ("best", "auto"):  # auto: a local model at its cross-validated scale
            c[r["method"]] = r
        else:
            sweeps[(r["case"], r["method"])].append(r)

# The share (%) of a row's output samples farther than 6 sigma from the points they were drawn
# at: moved onto another part of the surface, which the distance to the truth does not see
# (nlpss_accuracy's `# stray_pc,METHOD,PARAMS,PERCENT` lines, in accuracy.log after each row).
stray = {}
log_path = f"{out}/accuracy.log"
if os.path.exists(log_path):
    case = None
    for line in open(log_path):
        if line.startswith("# ") and ": bbox diagonal" in line:
            case = line[2:line.index(": bbox diagonal")]
        elif line.startswith("# stray_pc,") and case:
            f = line.strip().split(",")
            stray[(case, f[1], ",".join(f[2:-1]))] = float(f[-1])


def stray_cell(case, r):
    v = stray.get((case, r["method"], r["params"])) if r else None
    return "" if v is None else f"{v:.3f}"


def parse(case):
    f = case.split(";")
    return f[0], int(f[1][2:]), float(f[2][6:]), f[3]

def row_label(case):
    """The first cell of a table row: shape, sigma and the sampling if not uniform."""
    shape, _, sigma, sampling = parse(case)
    return f"| {shape} {sigma:g} %{'' if sampling == 'uniform' else ' ' + sampling} | "


def pc(row, diag, key="rms"):
    return 100 * row[key] / diag


def best_local(c):
    rows = [c[m] for m in LOCAL if m in c]
    return min(rows, key=lambda r: r["rms"]) if rows else None


lines = []
if cases:
    N = parse(next(iter(cases)))[1]
    # error versus noise per shape (uniform sampling)
    shapes = OrderedDict()
    for case, c in cases.items():
        shape, n, sigma, sampling = parse(case)
        if sampling == "uniform":
            shapes.setdefault(shape, []).append((sigma, c))
    multi = {s: v for s, v in shapes.items() if len(v) > 1}
    if multi:
        cols = min(3, len(multi))
        rows_ = (len(multi) + cols - 1) // cols
        fig, axes = plt.subplots(rows_, cols, figsize=(4.6 * cols, 3.6 * rows_), squeeze=False)
        for ax, (shape, v) in zip(axes.flat, multi.items()):
            v.sort(key=lambda x: x[0])
            for m in NL + LOCAL + TWO:
                pts = [(s, pc(c[m], c["diag"])) for s, c in v if m in c]
                if len(pts) > 1 and m != "hpss":
                    col, mk, ls = STYLE[m]
                    ax.plot(*zip(*pts), color=col, marker=mk, ls=ls, label=LABEL[m])
            ax.plot([s for s, _ in v], [pc(c["input"], c["diag"]) * 0.25 for s, c in v], color="0.8", lw=4,
                    label="noisy input / 4", zorder=0)
            ax.set_title(f"{shape}, N = {N}", fontsize=9)
            ax.set_xlabel("noise sigma (% of bbox diagonal)", fontsize=8)
            ax.set_ylabel("RMS to true surface (% diag.)", fontsize=8)
            ax.tick_params(labelsize=7)
        for ax in list(axes.flat)[len(multi):]:
            ax.axis("off")
        axes.flat[0].legend(fontsize=6)
        plt.tight_layout()
        plt.savefig(f"{out}/bench_error_vs_noise.png", dpi=80)
        plt.close()

    # RMS relative to the best local method, every case
    names = list(cases)
    fig, ax = plt.subplots(figsize=(max(7, 0.55 * len(names)), 4.2))
    ms = [m for m in NL + ["apss", "rimls", "jet", "pcl"] + TWO if any(m in cases[k] for k in names)]
    w = 0.8 / max(1, len(ms))
    for j, m in enumerate(ms):
        ys = []
        for k in names:
            b = best_local(cases[k])
            ys.append(cases[k][m]["rms"] / b["rms"] if m in cases[k] and b else 0)
        ax.bar([i + (j - (len(ms) - 1) / 2) * w for i in range(len(names))], ys, w, color=STYLE[m][0], label=LABEL[m])
    ax.axhline(1.0, color="k", lw=0.8)
    labels = []
    for k in names:
        shape, n, sigma, sampling = parse(k)
        labels.append(f"{shape}\n{sigma:g}%{'' if sampling == 'uniform' else ' non-unif.'}")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(labels, fontsize=6, rotation=90)
    ax.set_ylim(0.5, 2.0)
    ax.set_ylabel("RMS / RMS of the best local method")
    ax.legend(fontsize=7, ncol=3)
    plt.tight_layout()
    plt.savefig(f"{out}/bench_relative_rms.png", dpi=80)
    plt.close()

    # tables
    lines.append(f"### NLPSS against the best local method ({N} samples; errors in % of the bbox diagonal)\n")
    lines.append("| case | noisy RMS | best local method | its RMS / p95 / normal | NLPSS defaults RMS / p95 / normal | ratio | "
                 "NLPSS best t0: RMS | ratio | NLPSS paper RMS | ratio | two-step RMS | ratio | stray % (best local / NLPSS) |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k, c in cases.items():
        shape, n, sigma, sampling = parse(k)
        b = best_local(c)
        d = c["diag"]
        nl = c.get("nlpss")
        win = nl and b and nl["rms"] < b["rms"]

        def ratio_cells(r, with_params=False):
            if not r:
                return "| | "
            w = r["rms"] < b["rms"]
            v = f"{'**' if w else ''}{pc(r, d):.3f}{'**' if w else ''}"
            if with_params:
                v += f" ({r['params']})"
            return f"| {v} | {r['rms'] / b['rms']:.2f} "

        lines.append(
            f"| {shape} {sigma:g} %{'' if sampling == 'uniform' else ' (' + sampling.replace('density=', 'density ') + ':1)'} "
            f"| {pc(c['input'], d):.3f} "
            f"| {LABEL[b['method']]} ({b['params'].replace(';', ', ')}) "
            f"| {pc(b, d):.3f} / {pc(b, d, 'p95'):.3f} / {b['normal_deg']:.1f} deg "
            + (f"| {'**' if win else ''}{pc(nl, d):.3f}{'**' if win else ''} / {pc(nl, d, 'p95'):.3f} / {nl['normal_deg']:.1f} deg "
               f"| {nl['rms'] / b['rms']:.2f} " if nl else "| | ")
            + ratio_cells(c.get("nlbest"), True) + ratio_cells(c.get("paper")) + ratio_cells(c.get("twostep"), True)
            + f"| {stray_cell(k, b)} / {stray_cell(k, nl)} |")
    lines.append("")
    if any("apss_auto" in c for c in cases.values()):
        # Automatic against automatic: what a user gets without a ground truth to tune on.
        lines.append("### Automatic against automatic: NLPSS defaults and APSS at its cross-validated scale "
                     "(select_local_scale; % of the bbox diagonal)\n")
        lines.append("| case | APSS automatic: RMS (t) | its ratio to the best swept APSS | NLPSS defaults RMS | NLPSS / APSS automatic |")
        lines.append("|---|---|---|---|---|")
        for k, c in cases.items():
            a, nl, ba = c.get("apss_auto"), c.get("nlpss"), c.get("apss")
            if not a:
                continue
            lines.append(row_label(k) + f"{pc(a, c['diag']):.3f} ({a['params']}) | "
                         + (f"{a['rms'] / ba['rms']:.3f}" if ba else "") + " | "
                         + (f"{pc(nl, c['diag']):.3f} | {nl['rms'] / a['rms']:.2f}" if nl else " | ") + " |")
        lines.append("")
    lines.append("### Best RMS of every method (% of the bbox diagonal; best swept setting)\n")
    ms = [m for m in NL + LOCAL + TWO if any(m in c for c in cases.values())]
    lines.append("| case | " + " | ".join(LABEL[m] for m in ms) + " |")
    lines.append("|---|" + "---|" * len(ms))
    for k, c in cases.items():
        b = best_local(c)
        cells = []
        for m in ms:
            if m not in c:
                cells.append("")
                continue
            v = f"{pc(c[m], c['diag']):.3f}"
            if m in LOCAL + TWO + ["nlbest"] and c[m]["params"]:
                v += f" ({c[m]['params'].replace(';', ', ')})"
            cells.append(f"**{v}**" if c[m] is b else v)
        lines.append(row_label(k) + " | ".join(cells) + " |")
    lines.append("")
    lines.append("### Mean normal error (degrees; same settings as above)\n")
    lines.append("| case | noisy (jet 18) | " + " | ".join(LABEL[m] for m in ms) + " |")
    lines.append("|---|---|" + "---|" * len(ms))
    for k, c in cases.items():
        lines.append(row_label(k) + f"{c['input']['normal_deg']:.1f} | "
                     + " | ".join(f"{c[m]['normal_deg']:.1f}" if m in c else "" for m in ms) + " |")
    lines.append("")
    lines.append("### Seconds per run (2 threads; best setting; local models include the kd-tree build)\n")
    lines.append("| case | " + " | ".join(LABEL[m] for m in ms) + " |")
    lines.append("|---|" + "---|" * len(ms))
    for k, c in cases.items():
        lines.append(row_label(k)
                     + " | ".join(f"{c[m]['seconds']:.1f}" if m in c else "" for m in ms) + " |")
    lines.append("")

# ---- throughput ----
tp_path = f"{out}/throughput.csv"
tp = list(csv.DictReader(open(tp_path))) if os.path.exists(tp_path) else []
if tp:
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    series = OrderedDict()
    for r in tp:
        series.setdefault((r["method"], r["threads"]), []).append((int(r["N"]), float(r["projections_per_s"])))
    for (m, th), v in series.items():
        v.sort()
        name = {"nlpss": "NLPSS filtering", "nlpss_exact": "NLPSS filtering, exact sum"}.get(m, f"local APSS, t = {m[6:]} s")
        lab = name + f", {th} thread{'s' if th != '1' else ''}"
        ax.loglog(*zip(*v), marker="o" if m.startswith("nlpss") else ".", ls="-" if th == "2" else "--",
                  color={"nlpss": "k", "nlpss_exact": "C1", "apss_t3": "C2"}.get(m, "C0"), label=lab)
    ax.loglog([25000, 173000, 413000], [6383, 689, 143], "rs-", label="paper Table I (hardware unknown)")
    ax.set_xlabel("samples N")
    ax.set_ylabel("projections per second")
    ax.legend(fontsize=7)
    plt.tight_layout()
    plt.savefig(f"{out}/bench_throughput.png", dpi=80)
    plt.close()
    lines.append("### Throughput (dimpled sphere, sigma 0.5 %; whole-set filtering, construction included)\n")
    lines.append("| method | threads | N | build (s) | sum (s) | total (s) | projections/s | peak memory (MiB) | sample RMS (% of diagonal) |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for r in tp:
        meth = {"nlpss": "NLPSS (defaults)", "nlpss_exact": "NLPSS (exact sum)"}.get(
            r["method"], r["method"].replace("apss_t", "local APSS t = ") + " s")
        rms = r.get("sample_rms") or ""
        rms = f"{100 * float(rms) / float(r['bbox_diagonal']):.4f}" if rms and r.get("bbox_diagonal") else ""
        lines.append(f"| {meth} "
                     f"| {r['threads']} | {r['N']} | {r['build_s']} | {r['sum_s']} | {r['total_s']} "
                     f"| {float(r['projections_per_s']):.0f} | {int(r['peak_kib'] or 0) / 1024:.0f} | {rms} |")
    lines.append("")

open(f"{out}/tables.md", "w").write("\n".join(lines) + "\n")
print(f"wrote {out}/tables.md and plots")
