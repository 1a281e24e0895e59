#!/usr/bin/env python3
"""Where in a run selfsense loses to the open loop: for each run of `smasense-cli evaluate`, how
much of selfsense's squared error lies in the first onset (from the start until the true
displacement first reaches 60 % of its first-half maximum), its RMSE without that stretch beside
the open loop's, its largest error and the open loop's error at the same sample, and the record's
gain there: mm of displacement per ohm of R over the first onset and the median R sd in mm
(docs/information-limits.md, "The beam's matched runs"). Every figure comes from the command it
prints first.

usage: scripts/first_onset_share.py [--cli build/app/smasense-cli] [evaluate options...]
   e.g. scripts/first_onset_share.py --chain rig --system beam --plants matched --seeds 5
"""
import csv
import glob
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith('#')))
    col = lambda name: [float(r[name]) for r in rows]
    return col('t_s'), col('R_meas_ohm'), col('delta_true_mm'), col('delta_selfsense_mm'), \
        col('delta_openloop_mm'), col('R_var_ohm2') if rows and 'R_var_ohm2' in rows[0] else None


def figures(path):
    t, R, truth, ss, ol, rvar = load(path)
    n = len(t)
    es = [a - b for a, b in zip(ss, truth)]
    eo = [a - b for a, b in zip(ol, truth)]
    top = max(truth[:n // 2])
    end = next(i for i in range(n) if truth[i] - truth[0] > 0.6 * (top - truth[0]))
    start = next(i for i in range(n) if truth[i] - truth[0] > 0.05 * (top - truth[0]))
    sq = [x * x for x in es]
    first = sum(sq[:end])
    peak = max(range(n), key=lambda i: abs(es[i]))
    # The record's gain over the rise of the first onset: least-squares slope of R on delta.
    pts = [(truth[i], R[i]) for i in range(start, end) if math.isfinite(R[i])]
    md = sum(p[0] for p in pts) / len(pts)
    mr = sum(p[1] for p in pts) / len(pts)
    slope = sum((a - md) * (b - mr) for a, b in pts) / sum((a - md) ** 2 for a, _ in pts)
    sds = sorted(math.sqrt(v) for v in (rvar or [])[start:end] if math.isfinite(v))
    sd = sds[len(sds) // 2] if sds else float('nan')
    return {
        'rmse': math.sqrt(sum(sq) / n), 'ol': math.sqrt(sum(x * x for x in eo) / n),
        'share': first / sum(sq) if sum(sq) > 0 else 0.0, 'rest': math.sqrt((sum(sq) - first) / n),
        'end': t[end], 'peak': es[peak], 'peak_t': t[peak], 'ol_at_peak': eo[peak],
        'gain': 1.0 / abs(slope), 'sd_mm': sd / abs(slope),
    }


def main(argv):
    cli = os.path.join(ROOT, 'build', 'app', 'smasense-cli')
    if len(argv) >= 2 and argv[0] == '--cli':
        cli, argv = argv[1], argv[2:]
    if not os.path.exists(cli):
        sys.exit('first_onset_share.py: %s not found: build first (bash scripts/build.sh) or pass --cli PATH' % cli)
    with tempfile.TemporaryDirectory() as runs:
        cmd = [cli, 'evaluate', '--quiet', '--json', '--filter', 'selfsense', '--save-runs', runs] + argv
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit('smasense-cli evaluate failed (exit %d): %s' % (r.returncode, r.stderr.strip()))
        print('`%s`\n' % ' '.join(['smasense-cli'] + cmd[1:]).replace(runs, 'DIR'))
        print('| run | selfsense RMSE | open loop RMSE | share in the first onset | selfsense RMSE without it '
              '| selfsense max (t s) | open loop there | mm per ohm there | R sd there, mm |')
        print('|---|---|---|---|---|---|---|---|---|')
        for path in sorted(glob.glob(os.path.join(runs, '*.csv'))):
            f = figures(path)
            print('| %s | %.4f | %.4f | %.2f (to %.2f s) | %.4f | %+.3f (%.2f) | %+.3f | %.1f | %.2f |' % (
                os.path.basename(path)[:-4], f['rmse'], f['ol'], f['share'], f['end'], f['rest'], f['peak'],
                f['peak_t'], f['ol_at_peak'], f['gain'], f['sd_mm']))


if __name__ == '__main__':
    main(sys.argv[1:])
