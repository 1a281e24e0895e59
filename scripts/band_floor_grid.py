#!/usr/bin/env python3
"""Can any floor make selfsense's band calibrated both ways? The check behind docs/decisions.md 13
and 59 ("The band"), over runs saved by `smasense-cli evaluate --filter selfsense --save-runs DIR`.

Each sample's own variance is the reported one less the two floors the code adds (each hypothesis'
0.01 mm and the 2 % of |delta| stiffness term, in quadrature: scripts/band_by_zone.py). The grid then
rebuilds the band as c^2 own + f_zone^2 + (k delta)^2, with a floor per zone class (f_fwd: the passive
stretch after a forward transformation, f_act: inside a transformation, f_rest: every other sample),
and prints the points that keep every run at >= 80 % inside +-2 sigma, closest to 68 % inside +-1 sigma
first. The issue's band target is pooled 60-80 % / 90-98 % and every run >= 80 %.

usage: scripts/band_floor_grid.py [--step 4] DIR [DIR...]
   e.g. smasense-cli evaluate --chain rig --seeds 3 --filter selfsense --save-runs runs-rig
        smasense-cli evaluate --chain constant --seeds 3 --filter selfsense --save-runs runs-constant
        scripts/band_floor_grid.py runs-rig runs-constant
"""
import argparse
import csv
import glob
import os
import sys

FLOOR_MM, STIFF_FLOOR = 0.01, 0.02  # the code's floors (band_by_zone.py)
FWD, ACT, REST = 'fwd', 'act', 'rest'


def load(folder, step):
    runs = {}
    for path in sorted(glob.glob(os.path.join(folder, '*.csv'))):
        with open(path) as fh:
            rows = csv.reader(l for l in fh if not l.startswith('#'))
            head = next(rows)
            try:
                it, ie = head.index('delta_true_mm'), head.index('delta_selfsense_mm')
                isd, iz = head.index('delta_sd_selfsense_mm'), head.index('zone_selfsense')
            except ValueError as e:
                sys.exit('%s: not a run saved by evaluate --filter selfsense --save-runs (%s)' % (path, e))
            out, last = [], 0
            for i, r in enumerate(rows):
                z = int(float(r[iz]))
                if z != 0:
                    last = z
                if i % step:
                    continue
                t, e, sd = float(r[it]), float(r[ie]), float(r[isd])
                own2 = max(sd * sd - FLOOR_MM ** 2 - (STIFF_FLOOR * e) ** 2, 0.0)
                cls = ACT if z != 0 else (FWD if last == 2 else REST)
                out.append(((e - t) ** 2, own2, e * e, cls))
        runs[path] = out
    return runs


def coverage(runs, floors, k, c):
    n1 = n2 = n = bad = 0
    worst = 1.0
    for rs in runs.values():
        a1 = a2 = 0
        for q, own2, d2, cls in rs:
            v = c * c * own2 + floors[cls] ** 2 + k * k * d2
            a1 += q <= v
            a2 += q <= 4 * v
        n1, n2, n = n1 + a1, n2 + a2, n + len(rs)
        r2 = a2 / len(rs)
        worst, bad = min(worst, r2), bad + (r2 < 0.8)
    return n1 / n, n2 / n, worst, bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--step', type=int, default=4, help='use every N-th sample (default 4)')
    ap.add_argument('dirs', nargs='+')
    a = ap.parse_args()
    runs = {}
    for d in a.dirs:
        runs.update(load(d, a.step))
    if not runs:
        sys.exit('no runs found in %s' % ', '.join(a.dirs))
    fmt = '±1σ %.3f  ±2σ %.3f  worst run ±2σ %.3f  runs below 0.80: %d'
    print('%d runs' % len(runs))
    print('as shipped:     ' + fmt % coverage(runs, {FWD: FLOOR_MM, ACT: FLOOR_MM, REST: FLOOR_MM}, STIFF_FLOOR, 1.0))
    print('without floors: ' + fmt % coverage(runs, {FWD: 0, ACT: 0, REST: 0}, 0, 1.0))
    res = []
    for c in (0.5, 0.7, 1.0, 1.5):
        for k in (0.0, 0.005, 0.01):
            for fr in (0.0, 0.001, 0.002, 0.004):
                for ff in (0.002, 0.004, 0.006):
                    for fa in (0.0, 0.005, 0.01):
                        c1, c2, w, b = coverage(runs, {FWD: ff, ACT: fa, REST: fr}, k, c)
                        res.append((b, abs(c1 - 0.68), c, k, fr, ff, fa, c1, c2, w))
    res.sort()
    print('closest to 68 % inside ±1σ with no run below 0.80 inside ±2σ:')
    for b, _, c, k, fr, ff, fa, c1, c2, w in [x for x in res if x[0] == 0][:8]:
        print('  c %.1f k %.3f f_rest %.3f f_fwd %.3f f_act %.3f: ' % (c, k, fr, ff, fa) + fmt % (c1, c2, w, b))


if __name__ == '__main__':
    main()
