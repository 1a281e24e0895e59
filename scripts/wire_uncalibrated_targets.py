#!/usr/bin/env python3
"""Issue 19's uncalibrated targets, run by run: the table in docs/calibration.md, "Without a calibration".

For each wire of scripts/wire_calibration_study.py (a resistivity, the resistance model, the pre-stress,
the latent heat or eps_l off thesis-table-3.1), each test waveform (thesis-full, thesis-partial,
thesis-decaying, square-10s) and each seed, it simulates a recording (`simulate`, 0.05 ohm, 100 Hz) and
runs `selfsense` and the open loop with the builtin set and its default uncertainty
(`estimate --filter selfsense|openloop --json --out`). A run is judged against the issue's targets:

  accuracy  selfsense RMSE <= 1.5 x the open loop's RMSE + 0.005 mm, and <= 1/3 of the open loop's
            RMSE wherever that exceeds 0.05 mm;
  coverage  the truth inside selfsense's +-2 sigma band on >= 0.85 of the samples.

Verdicts:
  met       both targets met;
  warned    a target missed, the record cannot tell (below), and the model-inadequacy warning
            (`warnings` of selfsense in --json) fired no later than 10 s after t_x, the first sample
            whose error is both outside the band (|err| > 2 sigma) and above the run's accuracy limit;
  late      as warned, but the warning came later than t_x + 10 s;
  MISS      a target missed and no warning, or the record could tell (the warning does not excuse it).

Where the record cannot tell: the wire/waveform's linearised information limit
(`identifiability --params WIRE --nominal thesis-table-3.1 --waveform W --json`, prior A+wire: an estimator
that learns the resistivities and sigma0 too) is above the accuracy target computed from the linearised open
loop. `identifiability` cannot move the resistance model, lambda or eps_l: the resistance model is taken as
"cannot tell" (a xi-dependent resistivity error, which R confounds with h, Cv and the temperature shift as
it does the resistivities), lambda and eps_l as "can tell" (selfsense is expected to meet them).

usage: scripts/wire_uncalibrated_targets.py [--cli build/app/smasense-cli] [--seeds 1-5] [--jobs 2]
       [--cases 'rhoA +1 %,model 6.35'] [--waves thesis-full,...] [--work DIR] [--runs]
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import wire_calibration_study as study  # noqa: E402  (the same wires and waveforms)

WARN_WITHIN_S = 10.0
COVER_MIN = 0.85


def run(cli, args):
    r = subprocess.run([cli] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli %s failed (exit %d): %s' % (' '.join(args), r.returncode, r.stderr.strip()))
    return r.stdout


def accuracy_limit(ol_rmse):
    lim = 1.5 * ol_rmse + 0.005
    if ol_rmse > 0.05:
        lim = min(lim, ol_rmse / 3.0)
    return lim


def read_series(path):
    t, est, sd, true = [], [], [], []
    with open(path) as f:
        rows = csv.reader(line for line in f if not line.startswith('#'))
        head = next(rows)
        it, ie, isd, itr = (head.index(c) for c in ('t_s', 'delta_est_mm', 'delta_sd_mm', 'delta_true_mm'))
        for r in rows:
            try:
                t.append(float(r[it]))
                est.append(float(r[ie]))
                sd.append(float(r[isd]) if r[isd] else math.nan)
                true.append(float(r[itr]))
            except (ValueError, IndexError):
                continue
    return t, est, sd, true


def warning_times(ws):
    out = []
    for w in ws:
        if 'the model does not fit' not in w:
            continue  # the suspect-result rules (whole-run NIS, coverage) are not the live monitor
        m = re.search(r't = ([0-9.eE+-]+) s', w)
        if m:
            out.append((float(m.group(1)), w))
    return sorted(out)


def can_tell(cli, work, tag, plant, name, wave, cache):
    """True when the record can tell (the target is within the linearised information limit)."""
    if name.startswith('model'):
        return False, math.nan
    if not name.startswith(('rho', 'both rho', 'sigma0')):
        return True, math.nan
    key = (tag, wave)
    if key not in cache:
        d = json.loads(run(cli, ['identifiability', '--params', plant, '--nominal', 'thesis-table-3.1',
                                 '--waveform', wave, '--json']))
        by = {b['prior']: b for b in d['bounds']}
        ol, learned = d['open_loop_linearised_rmse_mm'], by['A+wire']['linearised_rmse_causal_mm']
        cache[key] = (learned <= accuracy_limit(ol), learned)
    return cache[key]


def one_run(cli, work, tag, plant, wave, seed, keep=False):
    rec = os.path.join(work, 'rec_%s_%s_%d.csv' % (tag, wave, seed))
    run(cli, ['simulate', '--params', plant, '--waveform', wave, '--seed', str(seed), '--out', rec, '--json'])
    res = {}
    for f in ('selfsense', 'openloop'):
        out = os.path.join(work, 'est_%s_%s_%d_%s.csv' % (tag, wave, seed, f))
        d = json.loads(run(cli, ['estimate', '--in', rec, '--params', 'thesis-table-3.1', '--filter', f,
                                 '--json', '--out', out]))
        res[f] = (d['filters'][f], out)
    s, s_out = res['selfsense']
    o = res['openloop'][0]
    lim = accuracy_limit(o['rmse_true_mm'])
    acc_ok = s['rmse_true_mm'] <= lim
    cov_ok = s['cover2sigma_true'] >= COVER_MIN
    t_x = math.nan
    if not (acc_ok and cov_ok):
        t, e, sd, tr = read_series(s_out)
        for k in range(len(t)):
            err = abs(e[k] - tr[k])
            if err > 2.0 * sd[k] and err > lim:
                t_x = t[k]
                break
    if not keep:
        os.remove(rec)
        for f in res.values():
            os.remove(f[1])
    return {'ss_rmse': s['rmse_true_mm'], 'ss_max': s['max_err_true_mm'], 'cov': s['cover2sigma_true'],
            'ol_rmse': o['rmse_true_mm'], 'limit': lim, 'acc_ok': acc_ok, 'cov_ok': cov_ok, 't_x': t_x,
            'warnings': warning_times(s.get('warnings', []))}


def verdict(r, tell):
    if r['acc_ok'] and r['cov_ok']:
        return 'met'
    if tell or not r['warnings']:
        return 'MISS'
    t_w = r['warnings'][0][0]
    t_x = r['t_x'] if not math.isnan(r['t_x']) else math.inf
    return 'warned' if t_w <= t_x + WARN_WITHIN_S else 'late'


def parse_seeds(s):
    if '-' in s:
        a, b = s.split('-')
        return list(range(int(a), int(b) + 1))
    return [int(x) for x in s.split(',')]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--cli', default=os.path.join(study.ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--seeds', default='1-5', help='e.g. 1-5 or 6,7,8')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--cases', default=None, help='comma-separated case names (default: all)')
    ap.add_argument('--waves', default=','.join(study.WAVES))
    ap.add_argument('--work', default=None)
    ap.add_argument('--runs', action='store_true', help='also print one row per run')
    ap.add_argument('--keep', action='store_true', help='keep the recordings and estimates in the work folder')
    a = ap.parse_args()
    if not os.path.exists(a.cli):
        sys.exit('wire_uncalibrated_targets.py: %s not found: build first (bash scripts/build.sh) or pass --cli' % a.cli)
    seeds = parse_seeds(a.seeds)
    waves = a.waves.split(',')
    names = [c.strip() for c in a.cases.split(',')] if a.cases else None
    work = a.work or tempfile.mkdtemp(prefix='wire-targets-')
    os.makedirs(work, exist_ok=True)
    base = json.load(open(study.BASE))
    cases = []
    for index, (name, edit) in enumerate(study.CASES):
        if names and name not in names:
            continue
        tag = '%02d' % index
        p = json.loads(json.dumps(base))
        p['name'] = 'wire-' + tag
        edit(p)
        path = os.path.join(work, 'plant_%s.json' % tag)
        json.dump(p, open(path, 'w'), indent=1)
        cases.append((name, tag, path))
    cache = {}
    jobs = {}
    with cf.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for name, tag, path in cases:
            for w in waves:
                for seed in seeds:
                    jobs[(name, w, seed)] = pool.submit(one_run, a.cli, work, tag, path, w, seed, a.keep)
        results = {k: f.result() for k, f in jobs.items()}
    print('command: scripts/wire_uncalibrated_targets.py --seeds %s' % a.seeds)
    if a.runs:
        print('| wire | waveform | seed | selfsense RMSE / max | open loop | limit | ±2σ | t_x s | first warning s | verdict |')
        print('|---|---|---|---|---|---|---|---|---|---|')
    rows = []
    totals = {'met': 0, 'warned': 0, 'late': 0, 'MISS': 0}
    for name, tag, path in cases:
        for w in waves:
            tell, lin = can_tell(a.cli, work, tag, path, name, w, cache)
            counts = {'met': 0, 'warned': 0, 'late': 0, 'MISS': 0}
            worst = {'ss': 0.0, 'ol': 0.0, 'cov': 1.0, 'max': 0.0}
            tw = []
            for seed in seeds:
                r = results[(name, w, seed)]
                v = verdict(r, tell)
                counts[v] += 1
                totals[v] += 1
                worst['ss'] = max(worst['ss'], r['ss_rmse'])
                worst['max'] = max(worst['max'], r['ss_max'])
                worst['ol'] = max(worst['ol'], r['ol_rmse'])
                worst['cov'] = min(worst['cov'], r['cov'])
                if r['warnings']:
                    tw.append(r['warnings'][0][0])
                if a.runs:
                    print('| %s | %s | %d | %.4f / %.3f | %.4f | %.4f | %.2f | %s | %s | %s |' % (
                        name, w, seed, r['ss_rmse'], r['ss_max'], r['ol_rmse'], r['limit'], r['cov'],
                        '-' if math.isnan(r['t_x']) else '%.1f' % r['t_x'],
                        '%.1f' % r['warnings'][0][0] if r['warnings'] else '-', v))
            rows.append((name, w, tell, lin, worst, tw, counts))
    print()
    print('| wire | waveform | record can tell | selfsense worst RMSE / max | open loop worst | ±2σ worst | first warning (s, runs warned) | met / warned / late / MISS |')
    print('|---|---|---|---|---|---|---|---|')
    for name, w, tell, lin, worst, tw, c in rows:
        told = ('yes' if tell else 'no') + ('' if math.isnan(lin) else ' (lin. %.3f)' % lin)
        warn = '-' if not tw else '%.1f-%.1f (%d)' % (min(tw), max(tw), len(tw))
        print('| %s | %s | %s | %.4f / %.3f | %.4f | %.2f | %s | %d / %d / %d / %d |' % (
            name, w, told, worst['ss'], worst['max'], worst['ol'], worst['cov'], warn,
            c['met'], c['warned'], c['late'], c['MISS']))
    n = sum(totals.values())
    print()
    print('runs: %d; met %d, warned %d, late %d, MISS %d' % (n, totals['met'], totals['warned'], totals['late'],
                                                              totals['MISS']))


if __name__ == '__main__':
    main()
