#!/usr/bin/env python3
"""The smoother's tables of docs/offline-estimators.md: `smasense-cli evaluate --filter
selfsense,smoother` on the constant-noise and the rig chain, per plant case the RMSE against the
truth of selfsense and of the smoother (the root mean square of the runs' RMSE), their ratio and
the smoother's band (truth inside ±1σ / ±2σ, the mean of the runs' shares); then the pooled line,
the ratio per waveform, and the runs whose truth lies inside ±2σ on less than 80 % of the samples
(decision 28's floors). Every figure comes from the commands it prints first.

usage: scripts/smoother_table.py [--cli build/app/smasense-cli] [--chains constant,rig]
                                 [--filter smoother] [evaluate options...]
   e.g. scripts/smoother_table.py --seeds 5 --first-seed 31        (held out)
        scripts/smoother_table.py --seeds 5 --first-seed 21        (tuning)
"""
import json
import math
import os
import subprocess
import sys
from collections import OrderedDict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def evaluate(cli, chain, smoother, extra):
    cmd = [cli, 'evaluate', '--quiet', '--json', '--chain', chain, '--filter', 'selfsense,' + smoother] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli evaluate failed (exit %d): %s' % (r.returncode, r.stderr.strip()))
    return cmd, json.loads(r.stdout)


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float('nan')


def mean(v):
    return sum(v) / len(v) if v else float('nan')


def summary(runs, smoother):
    s = [x['filters']['selfsense']['rmse_true_mm'] for x in runs]
    m = [x['filters'][smoother]['rmse_true_mm'] for x in runs]
    c1 = [x['filters'][smoother]['cover1sigma_true'] for x in runs]
    c2 = [x['filters'][smoother]['cover2sigma_true'] for x in runs]
    return rms(s), rms(m), rms(s) / rms(m), mean(c1), mean(c2), sum(1 for c in c2 if c < 0.8)


def grouped(runs, key):
    g = OrderedDict()
    for run in runs:
        g.setdefault(run[key], []).append(run)
    return g


def main(argv):
    if any(a in ('-h', '--help') for a in argv):
        print(__doc__.strip())
        return
    cli = os.path.join(ROOT, 'build', 'app', 'smasense-cli')
    chains = ['constant', 'rig']
    smoother = 'smoother'
    rest = []
    i = 0
    while i < len(argv):
        if argv[i] == '--cli' and i + 1 < len(argv):
            cli = argv[i + 1]
            i += 2
        elif argv[i] == '--chains' and i + 1 < len(argv):
            chains = argv[i + 1].split(',')
            i += 2
        elif argv[i] == '--filter' and i + 1 < len(argv):
            smoother = argv[i + 1]
            i += 2
        else:
            rest.append(argv[i])
            i += 1
    if not os.path.exists(cli):
        sys.exit('smoother_table.py: %s not found: build first (bash scripts/build.sh) or pass --cli PATH' % cli)
    results = OrderedDict()
    for chain in chains:
        cmd, d = evaluate(cli, chain, smoother, rest)
        print('`%s`' % ' '.join(['smasense-cli'] + cmd[1:]))
        results[chain] = d['runs']
    print()
    head = '| plant |' + ''.join(' %s: selfsense | %s | ratio | ±1σ / ±2σ | below 0.8 |' % (c, smoother)
                                 for c in chains)
    print(head)
    print('|---|' + '---|---|---|---|---|' * len(chains))
    plants = OrderedDict()
    for chain in chains:
        for plant, runs in grouped(results[chain], 'plant').items():
            plants.setdefault(plant, {})[chain] = runs
    rows = list(plants.items()) + [('pooled', {c: results[c] for c in chains})]
    for plant, per in rows:
        cells = ''
        for chain in chains:
            a, b, q, c1, c2, low = summary(per[chain], smoother)
            cells += ' %.4f | %.4f | %.2f | %.2f / %.2f | %d |' % (a, b, q, c1, c2, low)
        print('| %s |%s' % (plant, cells))
    print()
    for chain in chains:
        parts = []
        for wave, runs in grouped(results[chain], 'waveform').items():
            a, b, q, _, _, _ = summary(runs, smoother)
            parts.append('%s %.4f -> %.4f (%.2fx)' % (wave, a, b, q))
        print('%s by waveform: %s' % (chain, '; '.join(parts)))
    for chain in chains:
        low = ['%s %s seed %d (%.2f)' % (x['plant'], x['waveform'], x['seed'], x['filters'][smoother]['cover2sigma_true'])
               for x in results[chain] if x['filters'][smoother]['cover2sigma_true'] < 0.8]
        print('%s runs below 0.8 inside ±2σ: %s' % (chain, ', '.join(low) if low else 'none'))


if __name__ == '__main__':
    main(sys.argv[1:])
