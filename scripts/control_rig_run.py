#!/usr/bin/env python3
"""Closed-loop control on the simulated rig itself (docs/control.md, "Targets"): runs

    smasense-cli run --control displacement --setpoint setpoint-steps --as-fast-as-possible
                     --record-truth --out <tmp>/r.csv [extra run args...]

and prints the RMS of the true displacement against the set-point over the last 10 s of each
20 s step of `setpoint-steps` (1/4, 1/2, 3/4 of the stroke), from the recording's
`delta_true_mm` and `delta_ref_mm` columns.

usage: scripts/control_rig_run.py [--cli build/app/smasense-cli] [extra run args, e.g. --gains FILE]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--cli', default=os.path.join(ROOT, 'build', 'app', 'smasense-cli'))
    args, extra = ap.parse_known_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, 'r.csv')
        cmd = [args.cli, 'run', '--control', 'displacement', '--setpoint', 'setpoint-steps',
               '--as-fast-as-possible', '--record-truth', '--out', out] + extra
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(out) as fh:
            rows = list(csv.DictReader(l for l in fh if not l.startswith('#')))
    for k, (a, b) in enumerate([(10, 20), (30, 40), (50, 60)]):
        e = []
        for r in rows:
            t = float(r['t_s'])
            if a <= t < b and r['delta_ref_mm'] not in ('', 'nan') and r['delta_true_mm'] not in ('', 'nan'):
                e.append(float(r['delta_true_mm']) - float(r['delta_ref_mm']))
        if not e:
            sys.exit('step %d: no samples with delta_true_mm and delta_ref_mm in [%d, %d) s' % (k + 1, a, b))
        print('step %d (%d-%d s): rms %.3f mm over %d samples' % (k + 1, a, b, math.sqrt(sum(x * x for x in e) / len(e)), len(e)))


if __name__ == '__main__':
    main()
