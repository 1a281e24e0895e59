#!/usr/bin/env python3
"""What the rig's resistance record can tell about the spring plant cases of `evaluate` (issue 18).

For each plant case that `selfsense` misses a rig-chain target on (h0.9, cv0.9, T+5, combined, and
matched for reference) and each waveform, it runs
    smasense-cli identifiability --chain rig --params PLANT --nominal thesis-table-3.1 --waveform W --json
(the built-in simulated rig's divider, ADC and averaging at the wire's V and R; no information where
the rig reports no R) and prints one Markdown row: the samples without R, the median R sd, the open
loop's linearised RMSE, the linearised causal RMSE of the Bayes estimator with selfsense's priors (A),
and A's causal Cramer-Rao bound, in mm. The linearised figures are first-order: a guide to which
targets are within the information of the record, not a score (`evaluate --chain rig` scores).

usage: scripts/rig_information_limit.py [--cli build/app/smasense-cli] [--rig FILE] [--work DIR]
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


def deviate(h=1.0, cv=1.0, dT=0.0):
    """The plant cases of core/analysis/evaluation_targets.cpp, as parameter-file edits."""
    def edit(p):
        p['thermal']['convection']['scale'] = p['thermal']['convection'].get('scale', 1.0) * h
        for k in ('Cva_J_per_K_mm3', 'Cvm_J_per_K_mm3'):
            p['material'][k] *= cv
        for k in ('As_C', 'Af_C', 'Ms_C', 'Mf_C'):
            p['material'][k] += dT
    return edit


CASES = [
    ('matched', deviate()),
    ('h0.9', deviate(h=0.9)),
    ('cv0.9', deviate(cv=0.9)),
    ('T+5', deviate(dT=5.0)),
    ('combined', deviate(h=0.9, cv=0.9, dT=5.0)),
]


def limit(cli, plant, wave, rig):
    args = [cli, 'identifiability', '--chain', 'rig', '--params', plant, '--nominal', 'thesis-table-3.1',
            '--waveform', wave, '--json'] + (['--rig', rig] if rig else [])
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli identifiability failed (exit %d): %s' % (r.returncode, r.stderr.strip()))
    d = json.loads(r.stdout)
    a = {b['prior']: b for b in d['bounds']}['A']
    return (d['samples_without_R'], d['samples'], d['rig_noise_ohm']['median'], d['open_loop_linearised_rmse_mm'],
            a['linearised_rmse_causal_mm'], a['delta_rmse_bound_causal_mm'])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--cli', default=os.path.join(ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--rig', help='a rig file (default: the built-in simulated rig)')
    ap.add_argument('--work', help='folder for the plant sets (default: a temporary one)')
    a = ap.parse_args()
    if not os.path.exists(a.cli):
        sys.exit('no smasense-cli at %s: build first (bash scripts/build.sh) or pass --cli' % a.cli)
    work = a.work or tempfile.mkdtemp(prefix='rig-limit-')
    os.makedirs(work, exist_ok=True)
    base = json.load(open(BASE))
    print('| plant | waveform | samples without R | median R sd (ohm) | open loop (lin.) | A (lin., causal) | A causal bound |')
    print('|---|---|---|---|---|---|---|')
    for name, edit in CASES:
        p = json.loads(json.dumps(base))
        p['name'] = 'plant ' + name
        edit(p)
        path = os.path.join(work, name.replace('+', 'p') + '.json')
        json.dump(p, open(path, 'w'), indent=1)
        for w in WAVES:
            blind, n, sd, ol, lin, bound = limit(a.cli, path, w, a.rig)
            print('| %s | %s | %d / %d | %.3f | %.4f | %.4f | %.4f |' % (name, w, blind, n, sd, ol, lin, bound))


if __name__ == '__main__':
    main()
