#!/usr/bin/env python3
"""The information limit of the smoother's target on the rig (docs/offline-estimators.md, issue 25
item 2): per plant case, on the rig chain's runs of a waveform (default square-10s, where the rig
measures no R during each 5 s at 0 V), the RMSE against the truth of selfsense, the smoother and
the exact smoothed Bayes estimate (`bayes-oracle --smoothed`: every sample given the whole record,
R_s and the stiffness known - a bound on any estimator with these priors), and the ratio
selfsense / oracle: whether 1.5x lower RMSE than selfsense is reachable there at all.

  1. `smasense-cli evaluate --chain rig --plants P --waveforms W --seeds N --first-seed S
     --filter selfsense,smoother --save-runs DIR --json` (kept as DIR/evaluate.json);
  2. per run `smasense-cli bayes-oracle --in DIR/<plant>_<waveform>_seed<N>.csv --plant <plant>
     --samples 1024 --final-samples 2048 --smoothed --json` (kept as DIR/<run>.oracle.json, so
     an interrupted run picks up where it stopped; a kept file made by another command is run again).

  3. with --others W2 (e.g. thesis-full,thesis-partial,thesis-decaying): `evaluate` on those
     waveforms too (same plants and seeds, kept as DIR/evaluate-others.json), and per case the
     ratio over all the waveforms with the exact smoothed estimate in the smoother's place on the
     oracle's runs: what the case's ratio would be if the smoother were exact where R is blind.

Per case the figures are the root mean square of the runs' RMSE; the oracle is Monte Carlo, so
its halves (the even and the odd final samples, two independent estimates) are printed too, as
the root mean square of each half over the case's runs, with the least effective sample size.

  --chain constant runs simulate's noise instead of the rig's; --prior selfsense runs the oracle
  with --unknowns 5 --prior selfsense (selfsense's own hypotheses, R_s and the stiffness learned):
  the bound for rs0.2 and ks1.05 too, where the default oracle is told what those cases get wrong.

usage: scripts/smoother_oracle_bound.py [--cli build/app/smasense-cli] [--dir DIR] [--chain rig]
           [--plants h0.9,h1.3,cv0.9,T+5,combined] [--waveforms square-10s]
           [--seeds 5] [--first-seed 31] [--samples 1024] [--final-samples 2048] [--threads 0]
           [--others thesis-full,thesis-partial,thesis-decaying] [--prior set|selfsense]
   e.g. scripts/smoother_oracle_bound.py --seeds 5 --first-seed 31        (held out)
"""
import json
import math
import os
import subprocess
import sys
import time
from collections import OrderedDict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# The heat-balance mismatch cases: the oracle is told R_s and the stiffness, which are rs0.2's and
# ks1.05's errors, so its figure bounds nothing there.
MISMATCH = 'h0.9,h1.3,cv0.9,T+5,combined'


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('%s failed (exit %d): %s' % (' '.join(cmd[:2]), r.returncode, r.stderr.strip()))
    return json.loads(r.stdout)


def cached(path, cmd):
    """cmd's JSON, kept at path with the command that made it: a kept file is taken only if the same
    command made it (another --seeds, --samples or --prior in the same DIR runs afresh)."""
    if os.path.exists(path):
        with open(path) as f:
            d = json.load(f)
        if d.get('_cmd') == cmd[1:]:
            return d
    t0 = time.time()
    d = run(cmd)
    d['_cmd'] = cmd[1:]
    d['wall_s'] = time.time() - t0
    with open(path, 'w') as f:
        json.dump(d, f)
    return d


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float('nan')


def parse(argv):
    o = {'cli': os.path.join(ROOT, 'build', 'app', 'smasense-cli'), 'dir': 'oracle-bound-runs',
         'plants': MISMATCH, 'waveforms': 'square-10s', 'seeds': '5', 'first-seed': '31',
         'samples': '1024', 'final-samples': '2048', 'threads': '0', 'others': '', 'chain': 'rig', 'prior': 'set'}
    i = 0
    while i < len(argv):
        key = argv[i][2:] if argv[i].startswith('--') else None
        if key not in o or i + 1 >= len(argv):
            sys.exit('smoother_oracle_bound.py: unknown or incomplete option %r (--help)' % argv[i])
        o[key] = argv[i + 1]
        i += 2
    return o


def evaluate(o, waveforms=None):
    path = os.path.join(o['dir'], 'evaluate.json' if waveforms is None else 'evaluate-others.json')
    cmd = [o['cli'], 'evaluate', '--quiet', '--json', '--chain', o['chain'], '--plants', o['plants'], '--waveforms',
           waveforms or o['waveforms'], '--seeds', o['seeds'], '--first-seed', o['first-seed'], '--filter',
           'selfsense,smoother']
    if waveforms is None:
        cmd += ['--save-runs', o['dir']]
    print('`%s`' % ' '.join(['smasense-cli'] + cmd[1:]))
    return cached(path, cmd)['runs']


def prior_args(o):
    if o['prior'] not in ('set', 'selfsense'):
        sys.exit('smoother_oracle_bound.py: --prior is set or selfsense')
    return ['--unknowns', '5', '--prior', 'selfsense'] if o['prior'] == 'selfsense' else []


def oracle(o, r):
    name = '%s_%s_seed%d' % (r['plant'], r['waveform'], r['seed'])
    path = os.path.join(o['dir'], name + '.oracle.json')
    cmd = [o['cli'], 'bayes-oracle', '--in', os.path.join(o['dir'], name + '.csv'), '--plant', r['plant'],
           '--samples', o['samples'], '--final-samples', o['final-samples'], '--smoothed', '--json',
           '--threads', o['threads']] + prior_args(o)
    d = cached(path, cmd)
    sys.stderr.write('%s: smoothed %.4f mm, %.0f s\n' % (name, d['smoothed_rmse_true_mm'], d['wall_s']))
    return d


def main(argv):
    if any(a in ('-h', '--help') for a in argv):
        print(__doc__.strip())
        return
    o = parse(argv)
    if not os.path.exists(o['cli']):
        sys.exit('smoother_oracle_bound.py: %s not found: build first (bash scripts/build.sh) or pass --cli PATH'
                 % o['cli'])
    os.makedirs(o['dir'], exist_ok=True)
    runs = evaluate(o)
    print('then per run `smasense-cli bayes-oracle --in %s/<plant>_<waveform>_seed<N>.csv --plant <plant> '
          '--samples %s --final-samples %s --smoothed --json%s`' % (o['dir'], o['samples'], o['final-samples'],
                                                                  ''.join(' ' + a for a in prior_args(o))))
    print()
    print('| run | selfsense | smoother | oracle causal | oracle smoothed (halves) | least ESS | selfsense / oracle | '
          'oracle h, Cv, ΔT_tr ± sd at the end | wall s |')
    print('|---|---|---|---|---|---|---|---|---|')
    cases = OrderedDict()
    for r in runs:
        d = oracle(o, r)
        s, m = r['filters']['selfsense']['rmse_true_mm'], r['filters']['smoother']['rmse_true_mm']
        q, h = d['smoothed_rmse_true_mm'], d['smoothed_rmse_true_mm_halves']
        pm, sd = d['posterior_mean'], d['posterior_sd']
        th = [pm[k] for k in ('ln_h_scale', 'ln_cv_scale', 'dTtr_C')]
        dtsd = sd['dTtr_C']
        print('| %s %s seed %d | %.4f | %.4f | %.4f | %.4f (%.4f, %.4f) | %.0f | %.2f | %.3f, %.3f, %.2f ± %.2f | %.0f |'
              % (r['plant'], r['waveform'], r['seed'], s, m, d['rmse_true_mm'], q, h[0], h[1],
                 min(d['smoothed_ess'], d['min_ess']), s / q, math.exp(th[0]), math.exp(th[1]), th[2], dtsd,
                 d.get('wall_s', float('nan'))))
        cases.setdefault(r['plant'], []).append((s, m, d['rmse_true_mm'], q, h[0], h[1]))
    print()
    print('| case (%s, seeds %s–%d) | selfsense | smoother | oracle causal | oracle smoothed (halves) | '
          'selfsense / smoother | selfsense / oracle smoothed (halves) |'
          % (o['waveforms'], o['first-seed'], int(o['first-seed']) + int(o['seeds']) - 1))
    print('|---|---|---|---|---|---|---|')
    rows = list(cases.items()) + [('pooled', [x for v in cases.values() for x in v])]
    for name, v in rows:
        s, m, c, q, h0, h1 = (rms([x[i] for x in v]) for i in range(6))
        print('| %s | %.4f | %.4f | %.4f | %.4f (%.4f, %.4f) | %.2f | %.2f (%.2f, %.2f) |'
              % (name, s, m, c, q, h0, h1, s / m, s / q, s / h0, s / h1))
    if o['others']:
        whole(o, runs, cases)


def whole(o, runs, cases):
    others = evaluate(o, o['others'])
    print()
    print('| case (%s and %s) | selfsense | smoother | ratio | the exact smoothed estimate in the smoother\'s place '
          'on %s: smoother | ratio (halves) |' % (o['waveforms'], o['others'], o['waveforms']))
    print('|---|---|---|---|---|---|')
    names = list(cases.keys()) + ['pooled']
    for name in names:
        v = [x for x in others if name in ('pooled', x['plant'])]
        sq = [x for k, c in cases.items() if name in ('pooled', k) for x in c]
        s = rms([x['filters']['selfsense']['rmse_true_mm'] for x in v] + [x[0] for x in sq])
        m = rms([x['filters']['smoother']['rmse_true_mm'] for x in v] + [x[1] for x in sq])
        th = [x['filters']['smoother']['rmse_true_mm'] for x in v]
        b, b0, b1 = (rms(th + [x[i] for x in sq]) for i in (3, 4, 5))
        print('| %s | %.4f | %.4f | %.2f | %.4f | %.2f (%.2f, %.2f) |' % (name, s, m, s / m, b, s / b, s / b0, s / b1))


if __name__ == '__main__':
    main(sys.argv[1:])
