#!/usr/bin/env python3
"""Thesis 6.3.4 on the simulated rig (docs/calibration.md, "ANN"): a wire off the set (h x 0.9,
Cv x 0.9: the filters keep thesis-table-3.1, so they have the "quantitative mismatch" of Fig. 6.3a)
is recorded through the product's simulated rig (dividers, 10-bit ADC, laser) on one continuous
sine (the builtin sine-0.1Hz, 1.1-6.5 V at 0.1 Hz, 60 s) and on the thesis's four test inputs
(sines from 0 V to a peak of 6.4 V or 4.5 V at 0.1 Hz and 0.2 Hz, 60 s). ANN-I (on ekf-explicit
and on selfsense) and ANN-II are trained on the sine record only and scored against the laser on
the four, next to their base filters, selfsense and the open loop. Each figure is the mean over the
record seeds (each seed: fresh rig noise for training and test records; the networks' seed is the
record seed), the worst seed in brackets.

usage: scripts/ann_reproduction.py [--cli build/app/smasense-cli] [--seeds 11,12,13] [--keep DIR]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TESTS = [('6.4 V, 0.1 Hz', 6.4, 0.1), ('6.4 V, 0.2 Hz', 6.4, 0.2), ('4.5 V, 0.1 Hz', 4.5, 0.1),
         ('4.5 V, 0.2 Hz', 4.5, 0.2)]
MEASURED_V = 1.1  # the training sine's lowest voltage


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('failed (exit %d): %s\n%s' % (r.returncode, ' '.join(cmd), r.stderr.strip()))
    return r.stdout


def write_json(path, obj):
    with open(path, 'w') as f:
        json.dump(obj, f, indent=2)


def rig_file(d, seed):
    with open(os.path.join(ROOT, 'resources', 'rigs', 'simulated.json')) as f:
        rig = json.load(f)
    rig['name'] = 'simulated-h0.9-cv0.9'
    rig['simulation'].update({'h_scale': 0.9, 'cv_scale': 0.9, 'seed': seed, 'real_time': False})
    path = os.path.join(d, 'rig-%d.json' % seed)
    write_json(path, rig)
    return path


def sine(d, peak, freq):
    path = os.path.join(d, 'sine-%gV-%gHz.json' % (peak, freq))
    write_json(path, {'type': 'sine', 'name': 'sine-%gV-%gHz' % (peak, freq), 'duration_s': 60, 'Vmax_V': 10,
                      'offset_V': peak / 2, 'amplitude_V': peak / 2, 'frequency_Hz': freq, 'phase_deg': -90})
    return path


def record(cli, d, rig, wave, name):
    out = os.path.join(d, name + '.csv')
    run([cli, 'run', '--rig', rig, '--waveform', wave, '--params', 'thesis-table-3.1', '--filter', 'openloop',
         '--as-fast-as-possible', '--record-truth', '--quiet', '--out', out])
    return out


def scores(path, min_v):
    """RMSE and max error against the laser over the samples with V_sma_V >= min_v."""
    with open(path) as f:
        rows = list(csv.DictReader(l for l in f if not l.startswith('#')))
    err = [float(r['delta_est_mm']) - float(r['delta_meas_mm']) for r in rows
           if float(r['V_sma_V']) >= min_v and r['delta_meas_mm'] not in ('', 'nan')]
    return (sum(e * e for e in err) / len(err)) ** 0.5, max(abs(e) for e in err)


def table(res, cols, key):
    print('| test input | ' + ' | '.join(cols) + ' |')
    print('|---' * (len(cols) + 1) + '|')
    for label, _, _ in TESTS:
        cells = []
        for col in cols:
            v = res[(label, col) + key]
            rm = sum(x[0] for x in v) / len(v)
            mx = sum(x[1] for x in v) / len(v)
            cells.append('%.3f (%.3f) / %.3f' % (rm, max(x[0] for x in v), mx))
        print('| %s | %s |' % (label, ' | '.join(cells)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--cli', default=os.path.join(ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--seeds', default='11,12,13')
    ap.add_argument('--keep', help='keep the recordings and nets in this folder')
    a = ap.parse_args()
    seeds = [int(s) for s in a.seeds.split(',')]
    d = a.keep or tempfile.mkdtemp(prefix='sma-ann-')
    os.makedirs(d, exist_ok=True)
    waves = [sine(d, p, f) for _, p, f in TESTS]
    cols = ['ANN-I (ekf-explicit)', 'ANN-II', 'ekf-explicit', 'ANN-I (selfsense)', 'selfsense', 'openloop']
    res = {}  # (test, col) -> [(rmse, max)]
    for seed in seeds:
        rig = rig_file(d, seed)
        train = record(cli=a.cli, d=d, rig=rig, wave='sine-0.1Hz', name='train-%d' % seed)
        nets = {}
        for col, kind, flt in [('ANN-I (ekf-explicit)', 'ekf', 'ekf-explicit'), ('ANN-II', 'direct', 'ekf-explicit'),
                               ('ANN-I (selfsense)', 'ekf', 'selfsense')]:
            net = os.path.join(d, 'net-%s-%s-%d.json' % (kind, flt, seed))
            run([a.cli, 'calibrate', 'ann', '--kind', kind, '--filter', flt, '--in', train, '--params',
                 'thesis-table-3.1', '--seed', str(seed), '--out', net, '--force', '--json'])
            nets[col] = 'ann:' + net
        for (label, _, _), wave in zip(TESTS, waves):
            rec = record(a.cli, d, rig, wave, 'test-%s-%d' % (os.path.basename(wave)[:-5], seed))
            for col in cols:
                flt = nets.get(col, col)
                out = os.path.join(d, 'est.csv')
                run([a.cli, 'estimate', '--in', rec, '--params', 'thesis-table-3.1', '--filter', flt, '--out', out,
                     '--json'])
                res.setdefault((label, col), []).append(scores(out, 0.0))
                res.setdefault((label, col, 'measured'), []).append(scores(out, MEASURED_V))
    print('`python3 scripts/ann_reproduction.py --seeds %s`: RMSE (worst seed) / max against the laser, mm, '
          'mean over the seeds\n' % a.seeds)
    print('All samples:\n')
    table(res, cols, ())
    print('\nOnly samples with V_sma_V >= %.1f V (where the rig measures R and the training record has data):\n'
          % MEASURED_V)
    table(res, cols, ('measured',))
    if not a.keep:
        print('\n(recordings in %s)' % d)


if __name__ == '__main__':
    main()
