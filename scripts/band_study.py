#!/usr/bin/env python3
"""How the ±σ band of selfsense would cover the truth with other floors or a scale: the study behind
"The band is too wide, not too narrow" in docs/selfsense-estimator.md.

It records one run per plant case and waveform on the built-in simulated rig (`smasense-cli run
--record-truth`, seed 1), runs `estimate --filter selfsense --out` over each, and takes the filters'
own variance out of the reported band by removing the two floors that selfsense adds (each
hypothesis' displacement floor 0.01 mm and the stiffness term 0.02·|δ|: the code's defaults,
ManifoldPriors::deltaFloor_mm and SelfsenseOptions::stiffBandFloor). It then prints, for a grid of
other floors and a scale k on the filters' own sd, the pooled share of samples whose truth lies
inside ±1σ and ±2σ, and the runs with less than 80 % inside ±2σ.

usage: scripts/band_study.py [--cli build/app/smasense-cli] [--work DIR]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = {
    'matched': [], 'h0.9': ['--wire-h-scale', '0.9'], 'h1.3': ['--wire-h-scale', '1.3'],
    'cv0.9': ['--wire-cv-scale', '0.9'], 'T+5': ['--wire-T-shift', '5'], 'ks1.05': ['--wire-stiffness-scale', '1.05'],
    'rs0.2': ['--wire-r-series', '0.2'],
    'combined': ['--wire-h-scale', '0.9', '--wire-cv-scale', '0.9', '--wire-T-shift', '5'],
}
WAVES = ['thesis-full', 'thesis-partial', 'thesis-decaying', 'square-10s']
FLOOR_MM, STIFF_FLOOR = 0.01, 0.02  # what selfsense adds today (see the docstring)


def run(cli, args):
    r = subprocess.run([cli] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli %s failed (exit %d): %s' % (' '.join(args), r.returncode, r.stderr.strip()))


def samples(path):
    with open(path) as f:
        rows = list(csv.reader(l for l in f if not l.startswith('#')))
    h = rows[0]
    ie, isd, it = h.index('delta_est_mm'), h.index('delta_sd_mm'), h.index('delta_true_mm')
    out = []
    for r in rows[1:]:
        try:
            d, sd, t = float(r[ie]), float(r[isd]), float(r[it])
        except (ValueError, IndexError):
            continue
        if math.isfinite(d) and math.isfinite(t) and sd > 0:
            own = max(sd * sd - FLOOR_MM ** 2 - (STIFF_FLOOR * d) ** 2, 1e-12)
            out.append((d - t, own, d))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--cli', default=os.path.join(ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--work', default=None)
    a = ap.parse_args()
    if not os.path.exists(a.cli):
        sys.exit('band_study.py: %s not found: build first (bash scripts/build.sh) or pass --cli PATH' % a.cli)
    work = a.work or tempfile.mkdtemp(prefix='band-study-')
    runs = []
    for case, opts in CASES.items():
        for w in WAVES:
            rec, est = os.path.join(work, 'r_%s_%s.csv' % (case, w)), os.path.join(work, 'e_%s_%s.csv' % (case, w))
            run(a.cli, ['run', '--rig', 'simulated', '--waveform', w, '--filter', 'openloop', '--as-fast-as-possible',
                        '--record-truth', '--quiet', '--out', rec] + opts)
            run(a.cli, ['estimate', '--in', rec, '--filter', 'selfsense', '--out', est])
            runs.append(('%s %s' % (case, w), samples(est)))
    print('runs: %d (built-in simulated rig, seed 1)' % len(runs))
    print('| floor mm | stiffness term | k | ±1σ | ±2σ | runs < 80 % inside ±2σ |')
    print('|---|---|---|---|---|---|')
    grid = [(FLOOR_MM, STIFF_FLOOR, 1.0)] + [(f, b, k) for f in (0.001, 0.002, 0.003) for b in (0.0, 0.003, 0.006)
                                             for k in (1.0, 0.7, 0.5)]
    for f, b, k in grid:
        n1 = n2 = n = 0
        low = []
        for name, s in runs:
            inside2 = 0
            for e, own, d in s:
                sd = math.sqrt(k * k * own + f * f + (b * d) ** 2)
                n1 += abs(e) <= sd
                inside2 += abs(e) <= 2 * sd
            n2 += inside2
            n += len(s)
            if s and inside2 / len(s) < 0.8:
                low.append('%s %.2f' % (name, inside2 / len(s)))
        print('| %.3f | %.3f·|δ| | %.1f | %.3f | %.3f | %d: %s |' % (f, b, k, n1 / n, n2 / n, len(low), ', '.join(low[:4])))


if __name__ == '__main__':
    main()
