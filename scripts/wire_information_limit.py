#!/usr/bin/env python3
"""Which of the uncalibrated wire targets (issue 19) the resistance record can reach at all.

For each wire of scripts/wire_calibration_study.py that differs from thesis-table-3.1 in a resistivity
or the pre-stress (the constants `identifiability` can move; the resistance model, lambda and eps_l
are not among them) and each test waveform, it runs
    smasense-cli identifiability --params WIRE --nominal thesis-table-3.1 --waveform W --json
(0.05 ohm, 100 Hz) and prints one Markdown row: the open loop's linearised RMSE; the linearised causal
RMSE of the Bayes estimator with selfsense's priors (A: the wire's constants held at the set's
values, as selfsense does); the same with the resistivities (2 %) and sigma0 (10 MPa) unknown too
(A+wire: what an estimator that learned them could reach); and the causal Cramer-Rao bound of
A+wire. All in mm. The linearised figures are first-order: a guide, not a score.

usage: scripts/wire_information_limit.py [--cli build/app/smasense-cli] [--work DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import wire_calibration_study as study  # noqa: E402  (the same wires and waveforms)

MOVABLE = [c for c in study.CASES if c[0].startswith(('rho', 'both rho', 'sigma0'))]


def limit(cli, plant, wave):
    r = subprocess.run([cli, 'identifiability', '--params', plant, '--nominal', 'thesis-table-3.1',
                        '--waveform', wave, '--json'], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli identifiability failed (exit %d): %s' % (r.returncode, r.stderr.strip()))
    d = json.loads(r.stdout)
    by = {b['prior']: b for b in d['bounds']}
    return (d['open_loop_linearised_rmse_mm'], by['A']['linearised_rmse_causal_mm'],
            by['A+wire']['linearised_rmse_causal_mm'], by['A+wire']['delta_rmse_bound_causal_mm'])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--cli', default=os.path.join(study.ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--work', help='folder for the wires (default: a temporary one)')
    a = ap.parse_args()
    if not os.path.exists(a.cli):
        sys.exit('no smasense-cli at %s: build first (bash scripts/build.sh) or pass --cli' % a.cli)
    work = a.work or tempfile.mkdtemp(prefix='wire-limit-')
    os.makedirs(work, exist_ok=True)
    base = json.load(open(study.BASE))
    print('| wire | waveform | open loop (lin.) | A: constants held (lin.) | A+wire: learned (lin.) | A+wire causal bound |')
    print('|---|---|---|---|---|---|')
    for name, edit in MOVABLE:
        p = json.loads(json.dumps(base))
        p['name'] = 'wire ' + name
        edit(p)
        path = os.path.join(work, name.replace(' ', '_').replace('%', 'pc').replace('+', 'p') + '.json')
        json.dump(p, open(path, 'w'), indent=1)
        for w in study.WAVES:
            ol, held, learned, bound = limit(a.cli, path, w)
            print('| %s | %s | %.4f | %.4f | %.4f | %.4f |' % (name, w, ol, held, learned, bound))


if __name__ == '__main__':
    main()
