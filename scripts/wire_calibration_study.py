#!/usr/bin/env python3
"""What `calibrate wire` buys: the table in docs/calibration.md, "Calibrating the wire".

For each wire that differs from thesis-table-3.1 in something the estimators do not learn (a
resistivity, the resistance model, the pre-stress, the latent heat, eps_l), it simulates a full and a
partial cycle with the laser (`simulate`, calibration seeds 101 and 102), runs `calibrate wire` on
them, and then scores `selfsense` with the builtin set and with the calibrated set on other
recordings of the same wire (thesis-full, thesis-partial, thesis-decaying, square-10s; seeds 1..N),
next to the open loop of the builtin set. Prints one Markdown row per wire: the worst RMSE and the
worst max error over the test runs, and the worst +-2 sigma coverage.

usage: scripts/wire_calibration_study.py [--cli build/app/smasense-cli] [--seeds 5] [--work DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BASE = os.path.join(ROOT, 'resources', 'params', 'thesis-table-3.1.json')
WAVES = ['thesis-full', 'thesis-partial', 'thesis-decaying', 'square-10s']


def scale(section, key, f):
    def edit(p):
        p[section][key] = p[section][key] * f
    return edit


def shift(section, key, d):
    def edit(p):
        p[section][key] = p[section][key] + d
    return edit


def modified(p):
    p['electrical']['resistivity_model'] = 'modified'


CASES = [
    ('rhoA +1 %', scale('material', 'rhoA_ohm_mm', 1.01)),
    ('rhoA -1 %', scale('material', 'rhoA_ohm_mm', 0.99)),
    ('rhoM +1 %', scale('material', 'rhoM_ohm_mm', 1.01)),
    ('rhoM -1 %', scale('material', 'rhoM_ohm_mm', 0.99)),
    ('both rho -2 %', lambda p: (scale('material', 'rhoA_ohm_mm', 0.98)(p), scale('material', 'rhoM_ohm_mm', 0.98)(p))),
    ('model 6.35', modified),
    ('sigma0 +8 MPa', shift('initial_state', 'sigma0_MPa', 8.0)),
    ('sigma0 -8 MPa', shift('initial_state', 'sigma0_MPa', -8.0)),
    ('lambda +25 %', scale('material', 'lambda_J_per_mm3', 1.25)),
    ('eps_l -5 %', scale('material', 'eps_l', 0.95)),
]


def run(cli, args):
    r = subprocess.run([cli] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli %s failed (exit %d): %s' % (' '.join(args), r.returncode, r.stderr.strip()))
    return r.stdout


def score(cli, rec, params):
    d = json.loads(run(cli, ['estimate', '--in', rec, '--params', params, '--filter', 'all', '--json']))['filters']
    s, o = d['selfsense'], d['openloop']
    return s['rmse_true_mm'], s['max_err_true_mm'], s['cover2sigma_true'], o['rmse_true_mm']


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--cli', default=os.path.join(ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--seeds', type=int, default=5)
    ap.add_argument('--work', default=None)
    a = ap.parse_args()
    if not os.path.exists(a.cli):
        sys.exit('wire_calibration_study.py: %s not found: build first (bash scripts/build.sh) or pass --cli PATH' % a.cli)
    work = a.work or tempfile.mkdtemp(prefix='wire-study-')
    os.makedirs(work, exist_ok=True)
    print('command: scripts/wire_calibration_study.py --seeds %d' % a.seeds)
    print('| wire | selfsense, builtin set: RMSE / max mm | open loop RMSE | selfsense, calibrated: RMSE / max mm | ±2σ (calibrated, worst) | resistance model | not identified |')
    print('|---|---|---|---|---|---|---|')
    for index, (name, edit) in enumerate(CASES):
        tag = '%02d' % index  # names such as 'rhoA +1 %' and 'rhoA -1 %' would share a file name
        plant = json.load(open(BASE))
        plant['name'] = 'wire-' + tag
        edit(plant)
        pfile = os.path.join(work, 'plant_%s.json' % tag)
        json.dump(plant, open(pfile, 'w'), indent=1)
        cal = []
        for w, seed in (('thesis-full', 101), ('thesis-partial', 102)):
            rec = os.path.join(work, 'cal_%s_%s.csv' % (tag, w))
            run(a.cli, ['simulate', '--params', pfile, '--waveform', w, '--seed', str(seed), '--out', rec, '--json'])
            cal += ['--in', rec]
        fitted = os.path.join(work, 'fitted_%s.json' % tag)
        fit = json.loads(run(a.cli, ['calibrate', 'wire'] + cal + ['--params', 'thesis-table-3.1', '--out', fitted,
                                                                   '--force', '--json']))
        worst_b, worst_c, worst_ol, worst_cov = [0, 0], [0, 0], 0, 1
        for w in WAVES:
            for seed in range(1, a.seeds + 1):
                rec = os.path.join(work, 'test_%s_%s_%d.csv' % (tag, w, seed))
                run(a.cli, ['simulate', '--params', pfile, '--waveform', w, '--seed', str(seed), '--out', rec, '--json'])
                rb, mb, _, ol = score(a.cli, rec, 'thesis-table-3.1')
                rc, mc, cc, _ = score(a.cli, rec, fitted)
                worst_b = [max(worst_b[0], rb), max(worst_b[1], mb)]
                worst_c = [max(worst_c[0], rc), max(worst_c[1], mc)]
                worst_ol = max(worst_ol, ol)
                worst_cov = min(worst_cov, cc)
        print('| %s | %.4f / %.3f | %.4f | %.4f / %.3f | %.2f | %s%s | %s |' % (
            name, worst_b[0], worst_b[1], worst_ol, worst_c[0], worst_c[1], worst_cov, fit['resistivity_model'],
            '' if fit['model_decided'] else ' (undecided)', ', '.join(fit['not_identified']) or '-'))
        sys.stdout.flush()


if __name__ == '__main__':
    main()
