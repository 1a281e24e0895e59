#!/usr/bin/env python3
"""The figures table of docs/selfsense-estimator.md ("Figures"), produced through the CLI the way issue 4
judges the estimator: each plant case is one edited copy of the builtin set given to
`smasense-cli simulate --params`, the filter gets the builtin itself (`estimate --params`), and
`estimate --filter all --json` scores every filter against the truth columns.

Prints one markdown row per case and waveform (open loop, best thesis variant per seed,
selfsense RMSE / max per seed, the verdict on the issue's targets 1-5; on the beam target 7 and
the factor over the open loop) and a summary of the targets. Needs only python3 and a built smasense-cli.

usage: scripts/selfsense_figures.py [--cli build/app/smasense-cli] [--seeds 1,3,7]
           [--cases matched,h0.9,...] [--waves thesis-full,...] [--system spring|beam]
"""
import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BUILTIN = 'thesis-table-3.1'
THESIS = ['ekf-implicit', 'ekf-explicit', 'ukf', 'ekf-varq', 'ekf-aug']
WAVES = ['thesis-full', 'thesis-partial', 'thesis-decaying', 'square-10s']
# name -> (label in the docs' table, edits); an edit is (kind, factor or shift)
CASES = {
    'matched': ('matched', []),
    'h0.9': ('h × 0.9', [('h', 0.9)]),
    'h1.3': ('h × 1.3', [('h', 1.3)]),
    'cv0.9': ('Cv × 0.9', [('cv', 0.9)]),
    'T+5': ('temperatures + 5 °C', [('dT', 5.0)]),
    'combo': ('h × 0.9, Cv × 0.9, + 5 °C', [('h', 0.9), ('cv', 0.9), ('dT', 5.0)]),
    'Rs0.2': ('R_s = 0.2 Ω', [('Rs', 0.2)]),
    'Ks1.05': ('Ks × 1.05', [('Ks', 1.05)]),
}


def plant_set(base, edits, system):
    """The builtin set moved by the case's edits (the JSON keys of docs/recording-format.md)."""
    p = copy.deepcopy(base)
    for kind, v in edits:
        if kind == 'h':
            conv = p['beam']['convection'] if system == 'beam' else p['thermal']['convection']
            conv['scale'] = conv.get('scale', 1.0) * v
        elif kind == 'cv':
            p['thermal']['cv_scale'] = p['thermal'].get('cv_scale', 1.0) * v
        elif kind == 'dT':
            for k in ('As_C', 'Af_C', 'Ms_C', 'Mf_C'):
                p['material'][k] += v
        elif kind == 'Rs':
            p['electrical']['R_series_ohm'] = p['electrical'].get('R_series_ohm', 0.0) + v
        elif kind == 'Ks':
            if system == 'beam':
                p['beam']['EI_Nmm2'] *= v
            else:
                p['spring']['Ks_N_per_mm'] *= v
    p['name'] = p.get('name', BUILTIN) + ' (plant case)'
    return p


def run(cli, args):
    r = subprocess.run([cli] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli %s failed (exit %d): %s' % (' '.join(args), r.returncode, r.stderr.strip()))
    return r.stdout


def score(cli, plant_json, wave, seed, system, work):
    rec = os.path.join(work, 'rec.csv')
    run(cli, ['simulate', '--params', plant_json, '--system', system, '--waveform', wave, '--seed', str(seed),
              '--out', rec])
    out = json.loads(run(cli, ['estimate', '--in', rec, '--filter', 'all', '--params', BUILTIN, '--system', system,
                               '--json']))
    return out['filters']


def beam_verdict(case, wave, ol, runs):
    """The beam: target 7 (h x 0.9 on thesis-full at least 3x better than the open loop); elsewhere
    how many times better than the open loop (the spring's targets do not apply)."""
    tally = {}
    if ol <= 0.03:
        return 'matched' if case == 'matched' else '–', tally
    q = [ol / s['rmse_true_mm'] for s in runs['self']]
    if case == 'h0.9' and wave == 'thesis-full':
        tally['7'] = (sum(x >= 3 for x in q), len(q))
    return '%.1f–%.1f× better than the open loop' % (min(q), max(q)), tally


def verdict(case, ol, best, runs):
    """Targets 1-5 of issue 4 per seed; returns (text, {target: (met, total)})."""
    miss, tally = [], {}

    def count(t, ok):
        m, n = tally.get(t, (0, 0))
        tally[t] = (m + ok, n + 1)
        return ok

    for seed, b, s in zip(runs['seeds'], best, runs['self']):
        rm, mx = s['rmse_true_mm'], s['max_err_true_mm']
        why = []
        if case == 'matched':
            if not count('1', rm <= 0.015 and mx <= 0.15): why.append('abs')
        elif case == 'Rs0.2':
            if not count('3', rm <= 0.025): why.append('abs')
        elif case == 'Ks1.05':
            if not count('4', rm <= ol / 2): why.append('%.2f×' % (rm / ol))
        else:
            if not count('2 abs', rm <= 0.025 and mx <= 0.2): why.append('abs')
            if ol > 0.03:
                if not count('2 ⅓ open loop', rm <= ol / 3): why.append('%.2f× open loop' % (rm / ol))
                if not count('2 ⅓ best thesis', rm <= b / 3): why.append('%.2f× best' % (rm / b))
        if not count('5', 0.7 <= s['mean_nis'] <= 1.5 and s['cover2sigma_true'] >= 0.85): why.append('honesty')
        if why: miss.append('s%d %s' % (seed, ' '.join(why)))
    return ('met' if not miss else 'missed: ' + ', '.join(miss)), tally


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--cli', default=os.path.join(ROOT, 'build', 'app', 'smasense-cli'))
    ap.add_argument('--seeds', default='1,3,7')
    ap.add_argument('--cases', default=','.join(CASES))
    ap.add_argument('--waves', default=','.join(WAVES))
    ap.add_argument('--system', default='spring', choices=['spring', 'beam'])
    a = ap.parse_args()
    if not (os.path.isfile(a.cli) and os.access(a.cli, os.X_OK)):
        sys.exit('selfsense_figures.py: no smasense-cli at %s: build first (bash scripts/build.sh) or name one '
                 'with --cli (e.g. --cli /usr/bin/smasense-cli for an installed copy)' % a.cli)
    seeds = [int(s) for s in a.seeds.split(',')]
    unknown = [c for c in a.cases.split(',') if c not in CASES]
    if unknown:
        sys.exit('unknown case(s) %s; known: %s' % (', '.join(unknown), ', '.join(CASES)))
    with open(os.path.join(ROOT, 'resources', 'params', BUILTIN + '.json')) as f:
        base = json.load(f)
    print('| plant | waveform | open loop | best thesis variant %s | %s | targets |' %
          (' / '.join('s%d' % s for s in seeds), ' | '.join('selfsense seed %d' % s for s in seeds)))
    print('|---|---|---|---|' + '---|' * len(seeds) + '---|')
    totals = {}
    with tempfile.TemporaryDirectory() as work:
        for case in a.cases.split(','):
            label, edits = CASES[case]
            plant_json = os.path.join(work, 'plant.json')
            with open(plant_json, 'w') as f:
                json.dump(plant_set(base, edits, a.system), f)
            for wave in a.waves.split(','):
                runs = {'seeds': seeds, 'self': []}
                best, ol = [], None
                for seed in seeds:
                    fl = score(a.cli, plant_json, wave, seed, a.system, work)
                    runs['self'].append(fl['selfsense'])
                    best.append(min(fl[t]['rmse_true_mm'] for t in THESIS))
                    # The open loop never reads R, so it is the same for every seed.
                    ol = (fl['openloop']['rmse_true_mm'], fl['openloop']['max_err_true_mm'])
                text, tally = (beam_verdict(case, wave, ol[0], runs) if a.system == 'beam' else
                               verdict(case, ol[0], best, runs))
                for t, (m, n) in tally.items():
                    tm, tn = totals.get(t, (0, 0))
                    totals[t] = (tm + m, tn + n)
                print('| %s | %s | %.4f / %.3f | %s | %s | %s |' % (
                    label, wave, ol[0], ol[1], ' / '.join('%.4f' % b for b in best),
                    ' | '.join('%.4f / %.3f' % (s['rmse_true_mm'], s['max_err_true_mm']) for s in runs['self']),
                    text))
                sys.stdout.flush()
    print()
    print('targets met: ' + ', '.join('%s %d/%d' % (t, m, n) for t, (m, n) in sorted(totals.items())))


if __name__ == '__main__':
    main()
