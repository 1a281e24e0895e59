#!/usr/bin/env python3
"""The band of the exact posterior against selfsense's (issue 18's band target; docs/information-limits.md,
"The band the record allows"): per run, the truth's share within ±1σ and ±2σ of selfsense's estimate
and of the exact Bayes estimate's (`bayes-oracle`: its posterior sd of the displacement, R_s and
the stiffness known), with both RMSEs and the oracle's least effective sample size. A calibrated
band is the posterior's, so the oracle's coverages say what the target (pooled ±1σ 0.60-0.80,
±2σ 0.90-0.98, every run >= 0.80 within ±2σ) asks of an estimator that is as sure as the record
allows and no surer.

  1. `smasense-cli evaluate --chain C --plants P --waveforms W --seeds N --first-seed S
     --filter selfsense --save-runs DIR --json` (kept as DIR/evaluate.json);
  2. per run `smasense-cli bayes-oracle --in DIR/<plant>_<waveform>_seed<N>.csv --plant <plant>
     --samples 2048 --final-samples 4096 --json` (kept as DIR/<run>.oracle.json with the command
     that made it; another command in the same DIR runs afresh).

Pooled: the mean of the runs' shares. The oracle is Monte Carlo: where its least effective
sample size is small its posterior rests on a few draws and its band is too narrow (its
coverages then understate what an exact band gives); the column says where.

usage: scripts/band_oracle_table.py [--cli build/app/smasense-cli] [--dir DIR] [--chain constant]
           [--plants matched,h0.9,h1.3,cv0.9,T+5,combined] [--waveforms thesis-full]
           [--seeds 2] [--first-seed 1] [--samples 2048] [--final-samples 4096] [--threads 0]
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from smoother_oracle_bound import cached  # noqa: E402  (the CLI's JSON, kept per command)


def parse(argv):
    o = {'cli': os.path.join(ROOT, 'build', 'app', 'smasense-cli'), 'dir': 'band-oracle-runs', 'chain': 'constant',
         'plants': 'matched,h0.9,h1.3,cv0.9,T+5,combined', 'waveforms': 'thesis-full', 'seeds': '2',
         'first-seed': '1', 'samples': '2048', 'final-samples': '4096', 'threads': '0'}
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ('-h', '--help'):
            print(__doc__.strip())
            sys.exit(0)
        k = a[2:] if a.startswith('--') else None
        if k not in o or i + 1 >= len(argv):
            sys.exit('band_oracle_table.py: unknown option or missing value: %s (--help)' % a)
        o[k] = argv[i + 1]
        i += 2
    return o


def main():
    o = parse(sys.argv[1:])
    os.makedirs(o['dir'], exist_ok=True)
    evp = os.path.join(o['dir'], 'evaluate.json')
    ev_cmd = [o['cli'], 'evaluate', '--quiet', '--json', '--chain', o['chain'], '--plants', o['plants'],
              '--waveforms', o['waveforms'], '--seeds', o['seeds'], '--first-seed', o['first-seed'],
              '--filter', 'selfsense', '--save-runs', o['dir']]
    print('`%s`, then per run `%s bayes-oracle --in RUN.csv --plant P --samples %s --final-samples %s --json`\n'
          % (' '.join(['smasense-cli'] + ev_cmd[1:]), 'smasense-cli', o['samples'], o['final-samples']))
    ev = cached(evp, ev_cmd)
    rows = []
    for r in ev['runs']:
        name = '%s_%s_seed%d' % (r['plant'], r['waveform'], r['seed'])
        orc = cached(os.path.join(o['dir'], name + '.oracle.json'),
                     [o['cli'], 'bayes-oracle', '--in', os.path.join(o['dir'], name + '.csv'), '--plant', r['plant'],
                      '--samples', o['samples'], '--final-samples', o['final-samples'], '--threads', o['threads'],
                      '--json'])
        s = r['filters']['selfsense']
        rows.append((r['plant'], r['waveform'], r['seed'], s, orc))
    print('| run | selfsense RMSE | ±1σ | ±2σ | exact RMSE | exact ±1σ | exact ±2σ | least ESS |')
    print('|---|---|---|---|---|---|---|---|')
    for p, w, seed, s, orc in rows:
        print('| %s %s seed %d | %.4f | %.3f | %.3f | %.4f | %.3f | %.3f | %.1f |' % (
            p, w, seed, s['rmse_true_mm'], s['cover1sigma_true'], s['cover2sigma_true'], orc['rmse_true_mm'],
            orc['cover1sigma_true'], orc['cover2sigma_true'], orc['min_ess']))
    n = len(rows)
    mean = lambda f: sum(f(x) for x in rows) / n
    below = lambda f: sum(1 for x in rows if f(x) < 0.8)
    print('\nPooled over %d runs (mean of the runs\' shares): selfsense ±1σ %.3f, ±2σ %.3f, %d runs below 0.80 '
          'within ±2σ; the exact posterior ±1σ %.3f, ±2σ %.3f, %d below 0.80 (least ESS %.1f-%.1f).' % (
              n, mean(lambda x: x[3]['cover1sigma_true']), mean(lambda x: x[3]['cover2sigma_true']),
              below(lambda x: x[3]['cover2sigma_true']), mean(lambda x: x[4]['cover1sigma_true']),
              mean(lambda x: x[4]['cover2sigma_true']), below(lambda x: x[4]['cover2sigma_true']),
              min(x[4]['min_ess'] for x in rows), max(x[4]['min_ess'] for x in rows)))


if __name__ == '__main__':
    main()
