# SPDX-License-Identifier: GPL-3.0-or-later
"""Plots of scripts/bench.sh: accuracy bars per case, NLPSS filtering time versus N."""
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1]
cases, best, nl, paper = [], [], [], []
for line in open(f"{out}/accuracy.txt"):
    m = re.match(r"(\S+) N=(\d+) sigma=([\d.]+)%", line)
    if m:
        cases.append(f"{m.group(1)}\n{m.group(3)}%")
        best.append(None); nl.append(None); paper.append(None)
    m = re.search(r"best APSS: t=\S+ RMS ([\d.e-]+)", line)
    if m: best[-1] = float(m.group(1))
    m = re.search(r"NLPSS-paper h=.*?RMS ([\d.e-]+)", line)
    if m: paper[-1] = float(m.group(1)); continue
    m = re.search(r"NLPSS h=.*?RMS ([\d.e-]+)", line)
    if m: nl[-1] = float(m.group(1))
fig, ax = plt.subplots(figsize=(max(6, 1.6 * len(cases)), 4))
x = range(len(cases))
ax.bar([i - 0.25 for i in x], [1.0 for _ in x], 0.25, label="best local APSS (scale sweep)")
ax.bar([i for i in x], [p / b if p and b else 0 for p, b in zip(paper, best)], 0.25, label="NLPSS, paper formulation")
ax.bar([i + 0.25 for i in x], [n / b if n and b else 0 for n, b in zip(nl, best)], 0.25, label="NLPSS, defaults")
ax.axhline(0.8, color="k", ls="--", lw=0.8, label="target 0.8")
ax.set_xticks(list(x)); ax.set_xticklabels(cases, fontsize=8)
ax.set_ylabel("RMS / best local APSS RMS"); ax.legend(fontsize=8)
plt.tight_layout(); plt.savefig(f"{out}/accuracy.png", dpi=90)

ns, ts = [], []
for line in open(f"{out}/throughput.txt"):
    m = re.search(r"N=(\d+) .*build ([\d.]+)s sum ([\d.]+)s", line)
    if m:
        ns.append(int(m.group(1))); ts.append(float(m.group(2)) + float(m.group(3)))
if ns:
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.loglog(ns, [n / t for n, t in zip(ns, ts)], "o-", label="NLPSS filtering, 2 threads (this package)")
    ax.loglog([25000, 173000, 413000], [6383, 689, 143], "s--", label="paper Table I (hardware unknown)")
    ax.set_xlabel("samples N"); ax.set_ylabel("projections per second"); ax.legend(fontsize=8)
    plt.tight_layout(); plt.savefig(f"{out}/throughput.png", dpi=90)
