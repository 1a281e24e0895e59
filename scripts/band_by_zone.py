#!/usr/bin/env python3
"""Where the ±σ band of an estimator covers the truth, and where it does not: the study behind
"The band" in docs/selfsense-estimator.md and docs/decisions.md 13.

It runs `smasense-cli evaluate --save-runs` (every extra argument goes to evaluate: --chain,
--plants, --waveforms, --seeds, --first-seed, --rig, ...) and prints, for one filter (default
selfsense), the share of samples whose truth lies inside ±1σ and ±2σ: pooled, by zone (0 passive,
1 reverse, 2 forward) and whether the sample has an R, by what the passive zone follows (before
any transformation, after a reverse one, after a forward one), by plant and waveform, and the runs
with less than 80 % inside ±2σ. A calibrated Gaussian band gives 0.68 and 0.95 everywhere.

--without-floors takes selfsense's two band floors back out (each hypothesis' 0.01 mm and the 2 % of
|δ| stiffness term, both added in quadrature, so sd_own² = sd² − 0.01² − (0.02 δ)² exactly: the code's
defaults ManifoldPriors::deltaFloor_mm and SelfsenseOptions::stiffBandFloor): the filters' own band.

usage: scripts/band_by_zone.py [--cli build/app/smasense-cli] [--filter selfsense] [--without-floors]
                               [evaluate args...]
"""
import argparse
import collections
import csv
import glob
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


FLOOR_MM, STIFF_FLOOR = 0.01, 0.02  # selfsense's band floors (see the docstring)


def read_run(path, f, without_floors=False):
    """(error, sd, zone, has R, zone the passive stretch follows) per sample of one saved run."""
    with open(path) as fh:
        rows = csv.reader(l for l in fh if not l.startswith('#'))
        head = next(rows)
        c = {k: i for i, k in enumerate(head)}
        for col in ('delta_' + f + '_mm', 'delta_sd_' + f + '_mm', 'zone_' + f, 'delta_true_mm', 'R_meas_ohm'):
            if col not in c:
                sys.exit('%s: no column %s (is %s among evaluate --filter?)' % (path, col, f))
        out, after = [], 'none'
        for r in rows:
            e = float(r[c['delta_' + f + '_mm']]) - float(r[c['delta_true_mm']])
            z = int(float(r[c['zone_' + f]]))
            if z == 1:
                after = 'reverse'
            elif z == 2:
                after = 'forward'
            sd = float(r[c['delta_sd_' + f + '_mm']])
            if without_floors:
                d = float(r[c['delta_' + f + '_mm']])
                sd = math.sqrt(max(0.0, sd * sd - FLOOR_MM ** 2 - (STIFF_FLOOR * d) ** 2))
            out.append((e, sd, z, r[c['R_meas_ohm']] not in ('', 'nan'), after))
        return out


def cover(samples):
    n = len(samples)
    return (sum(abs(s[0]) <= s[1] for s in samples) / n, sum(abs(s[0]) <= 2 * s[1] for s in samples) / n, n)


def line(label, samples):
    c1, c2, n = cover(samples)
    rms = math.sqrt(sum(s[0] ** 2 for s in samples) / n)
    sds = sorted(s[1] for s in samples)
    print('  %-34s %8d   %.3f   %.3f   %.4f   %.4f' % (label, n, c1, c2, rms, sds[n // 2]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--cli', default=os.path.join(ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--filter', default='selfsense')
    ap.add_argument('--without-floors', action='store_true', help="selfsense: the band without its two floors")
    a, rest = ap.parse_known_args()
    if a.without_floors and a.filter != 'selfsense':
        sys.exit('--without-floors is for selfsense only')
    with tempfile.TemporaryDirectory() as work:
        cmd = [a.cli, 'evaluate', '--quiet', '--json', '--filter', a.filter, '--save-runs', work] + rest
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit('%s failed (exit %d): %s' % (' '.join(cmd), r.returncode, r.stderr.strip()))
        runs = {os.path.basename(p)[:-4]: read_run(p, a.filter, a.without_floors) for p in sorted(glob.glob(os.path.join(work, '*.csv')))}
    if not runs:
        sys.exit('evaluate saved no runs')
    print('evaluate %s, filter %s%s: %d runs' % (' '.join(rest), a.filter,
                                                 ' without its floors' if a.without_floors else '', len(runs)))
    print('  %-34s %8s  %6s  %6s  %7s  %8s' % ('samples', 'n', 'in 1sd', 'in 2sd', 'rms err', 'median sd'))
    every = [s for v in runs.values() for s in v]
    line('pooled', every)
    groups = collections.defaultdict(list)
    for s in every:
        key = 'zone %d, %s' % (s[2], 'R' if s[3] else 'no R')
        if s[2] == 0:
            key += ', after ' + s[4]
        groups[key].append(s)
    for k in sorted(groups):
        line(k, groups[k])
    for pos, what in ((0, 'plant'), (1, 'waveform')):
        by = collections.defaultdict(list)
        for name, v in runs.items():
            by[name.rsplit('_seed', 1)[0].split('_', 1)[pos]] += v
        for k in sorted(by):
            line(what + ' ' + k, by[k])
    low = sorted((cover(v)[1], name) for name, v in runs.items() if cover(v)[1] < 0.8)
    print('runs with less than 80 %% inside ±2σ: %d of %d' % (len(low), len(runs)))
    for c2, name in low:
        print('  %-40s %.3f' % (name, c2))


if __name__ == '__main__':
    main()
