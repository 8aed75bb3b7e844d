#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""How right a progress bar's ETA was, from the log of `NLPSS_PROGRESS_LOG=FILE nlpss ...`
(one line per report: label, seconds since the bar started, fraction). For each bar: the ETA
it showed, elapsed (1 - f) / f, against the true remaining time, at every report after the
first 10 % of the bar's time; prints the worst ratio (the larger of shown / true and its
inverse), ignoring errors below 1 s (the bar's resolution).
   scripts/progress_eta.py LOG...
"""
import sys

for path in sys.argv[1:]:
    bars = {}
    with open(path) as log:
        for number, line in enumerate(log, 1):
            try:
                label, t, f = line.rstrip("\n").split("\t")
                bars.setdefault(label, []).append((float(t), float(f)))
            except ValueError:
                sys.exit("%s:%d: not a progress report (label, seconds, fraction; tab-separated)" % (path, number))
    if not bars:
        print("%s: no progress reports" % path)
    for label, reports in bars.items():
        total = reports[-1][0]
        worst = (1.0, 0.0, 0.0, 0.0, 0.0)
        for t, f in reports:
            if t < 0.1 * total or not 0 < f < 1:
                continue
            eta, true = t * (1 - f) / f, total - t
            if abs(eta - true) < 1.0 or eta <= 0 or true <= 0:
                continue
            r = max(eta / true, true / eta)
            if r > worst[0]:
                worst = (r, t, f, eta, true)
        print("%s: '%s' %.1f s, worst ETA ratio %.2f (at %.1f s, f = %.3f: shown %.1f s, true %.1f s)"
              % (path, label, total, *worst))
