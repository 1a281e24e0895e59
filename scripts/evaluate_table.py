#!/usr/bin/env python3
"""Markdown tables of `smasense-cli evaluate` for docs/selfsense-estimator.md ("Targets on the rig's
signal chain"): one row per plant case and waveform with the recommended estimator's RMSE and max
error against the truth over the seeds (worst seed), the open loop's RMSE, the band's coverage
(truth inside ±1σ and ±2σ, sample-weighted) and how many runs met their target; then the pooled
line. Every figure comes from the command it prints first.

usage: scripts/evaluate_table.py [--cli build/app/smasense-cli] [evaluate options...]
   e.g. scripts/evaluate_table.py --chain rig --seeds 5
        scripts/evaluate_table.py --chain rig --rig my-rig.json --system beam
"""
import json
import os
import subprocess
import sys
from collections import OrderedDict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main(argv):
    if argv and argv[0] in ('-h', '--help'):
        print(__doc__.strip())
        return
    cli = os.path.join(ROOT, 'build', 'app', 'smasense-cli')
    if len(argv) >= 2 and argv[0] == '--cli':
        cli, argv = argv[1], argv[2:]
    if not os.path.exists(cli):
        sys.exit('evaluate_table.py: %s not found: build first (bash scripts/build.sh) or pass --cli PATH' % cli)
    cmd = [cli, 'evaluate', '--quiet', '--json'] + argv
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli evaluate failed (exit %d): %s' % (r.returncode, r.stderr.strip()))
    try:
        d = json.loads(r.stdout)
    except json.JSONDecodeError:
        sys.exit('evaluate_table.py: `%s` printed no JSON (its first line: %r)'
                 % (' '.join(cmd), (r.stdout.splitlines() or [''])[0]))
    print('`%s`\n' % ' '.join(['smasense-cli'] + cmd[1:]))
    print('| plant | waveform | selfsense RMSE mm (worst seed) | max mm | open loop RMSE | ±1σ | ±2σ | met |')
    print('|---|---|---|---|---|---|---|---|')
    groups = OrderedDict()
    for run in d['runs']:
        groups.setdefault((run['plant'], run['waveform']), []).append(run)
    for (plant, wave), runs in groups.items():
        s = [x['filters']['selfsense'] for x in runs]
        o = [x['filters']['openloop'] for x in runs]
        n = len(runs)
        mean = lambda v: sum(v) / len(v)
        met = sum(1 for x in runs if x.get('target') and x.get('pass'))
        targets = sum(1 for x in runs if x.get('target'))
        print('| %s | %s | %.4f (%.4f) | %.3f | %.4f | %.2f | %.2f | %s |' % (
            plant, wave, mean([x['rmse_true_mm'] for x in s]), max(x['rmse_true_mm'] for x in s),
            max(x['max_err_true_mm'] for x in s), mean([x['rmse_true_mm'] for x in o]),
            mean([x['cover1sigma_true'] for x in s]), mean([x['cover2sigma_true'] for x in s]),
            '%d/%d' % (met, targets) if targets else '-'))
    p = d['pooled']['selfsense']
    v = d['verdict']
    print('\nPooled over %d runs: selfsense RMSE %.4f mm, max %.3f mm, truth inside ±1σ %.3f and ±2σ %.3f, '
          'mean NIS %.2f, %.1f µs/step; open loop RMSE %.4f mm. Targets met on %d of %d runs; the pooled band %s.'
          % (p['runs'], p['rmse_true_mm'], p['max_err_true_mm'], p['cover1sigma_true'], p['cover2sigma_true'],
             p['mean_nis'], p['us_per_step'], d['pooled']['openloop']['rmse_true_mm'], v['runs_passed'],
             v['runs_with_target'], 'is calibrated' if v['band_pass'] else 'is not: ' + v.get('band_why', '')))


if __name__ == '__main__':
    main(sys.argv[1:])
