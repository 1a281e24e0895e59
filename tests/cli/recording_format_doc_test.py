#!/usr/bin/env python3
"""Checks every recording writer against docs/recording-format.md (issue 24, item 6).

Runs the writers - `simulate --out`, `estimate --out` for every filter, `run --record-truth` (when
the CLI has it) - and requires every column and metadata key they write to have a row in the
document's tables, every documented column's unit to be the last part of its name (or `–`,
unitless), and the header's numbers to be shortest round-trip (noise_R_ohm from simulate and run).
The document is the one list: a new column or key needs a row there, nothing here.

usage: recording_format_doc_test.py <smasense-cli> <docs/recording-format.md> <work-dir>
"""
import os
import re
import shutil
import subprocess
import sys

# The unit cell of a column row -> the suffix its name must end in (None: unitless, '–').
UNIT_SUFFIX = {'s': 's', 'V': 'V', 'Ω': 'ohm', 'Ω²': 'ohm2', 'mm': 'mm', '°C': 'C', '°C²': 'C2', 'MPa': 'MPa',
               'MPa²': 'MPa2', '1/°C': 'per_C', 'µs': 'us', 'N': 'N', 'Hz': 'Hz', 'A': 'A', 'W': 'W', '–': None}


def doc_tables(path):
    """{'column': {name: unit}, 'key': {name: None}} from the tables whose header starts with column / key."""
    out = {'column': {}, 'key': {}}
    kind = None
    for line in open(path, encoding='utf-8'):
        cells = [c.strip() for c in line.strip().strip('|').split('|')] if line.startswith('|') else None
        if cells is None:
            kind = None
            continue
        if kind is None:
            kind = cells[0] if cells[0] in out else 'other'
            continue
        if kind == 'other' or set(cells[0]) <= set('-'):
            continue
        m = re.fullmatch(r'`([^`]+)`', cells[0])
        if not m:
            sys.exit('%s: row %r of a %s table does not start with a `name`' % (path, line.strip(), kind))
        out[kind][m.group(1)] = cells[1] if kind == 'column' else None
    return out


def header_of(path):
    keys, columns = [], None
    for line in open(path, encoding='utf-8'):
        if line.startswith('#'):
            m = re.match(r'#\s*([A-Za-z0-9_.-]+):', line)
            if m:
                keys.append(m.group(1))
            continue
        if line.strip():
            columns = line.strip().split(',')
            break
    return keys, columns


def run(cli, args, work):
    r = subprocess.run([cli] + args, cwd=work, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('smasense-cli %s failed (%d): %s' % (' '.join(args), r.returncode, r.stderr.strip()))
    return r.stdout


def main():
    cli, doc, work = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    tables = doc_tables(doc)
    problems = []
    for name, unit in tables['column'].items():
        if unit not in UNIT_SUFFIX:
            problems.append('%s: column %s: unknown unit %r (add it to UNIT_SUFFIX or use one of %s)'
                            % (doc, name, unit, ', '.join(UNIT_SUFFIX)))
        elif UNIT_SUFFIX[unit] and not name.endswith('_' + UNIT_SUFFIX[unit]):
            problems.append('%s: column %s is in %s but its name does not end in _%s' % (doc, name, unit, UNIT_SUFFIX[unit]))

    files = ['sim.csv']
    run(cli, ['simulate', '--waveform', 'square-2s', '--out', 'sim.csv'], work)
    filters = re.search(r'<name\|all>\s*\n\s*(.*?)\(default', run(cli, ['estimate', '--help'], work), re.S).group(1)
    # "a, b (recommended), ..., or all; offline also x (...), y (...) and ann:net.json (...)": the live
    # filters, then the offline ones (a trained net needs a training run first, so it is left out).
    live, _, offline = filters.partition(';')
    names = [f for f in re.findall(r'[a-z][a-z-]+', live.replace('or all', '')) if f not in ('recommended', 'or')]
    names += re.findall(r'(?:^|[\s,])([a-z][a-z-]+) \(', offline)
    if len(names) < 5:
        sys.exit('could not read the filters from estimate --help (found %s)' % names)
    for f in names:
        run(cli, ['estimate', '--in', 'sim.csv', '--filter', f, '--out', 'est-%s.csv' % f], work)
        files.append('est-%s.csv' % f)
    if subprocess.run([cli, 'run', '--help'], capture_output=True).returncode == 0:
        run(cli, ['run', '--rig', 'simulated', '--waveform', 'square-2s', '--filter', 'selfsense', '--as-fast-as-possible',
                  '--record-truth', '--quiet', '--out', 'run.csv'], work)
        files.append('run.csv')
    for f in files:
        keys, columns = header_of(os.path.join(work, f))
        for k in keys:
            if k not in tables['key']:
                problems.append('%s writes metadata key %s, which %s does not list' % (f, k, doc))
        for c in columns or []:
            if c not in tables['column']:
                problems.append('%s writes column %s, which %s does not list' % (f, c, doc))
    # The header's numbers: shortest round-trip, the same from simulate and run.
    for f in ('sim.csv', 'run.csv'):
        p = os.path.join(work, f)
        if os.path.exists(p):
            noise = [l.split(':', 1)[1].strip() for l in open(p) if l.startswith('# noise_R_ohm:')]
            if noise != ['0.05']:
                problems.append('%s: noise_R_ohm is %s, not 0.05 (shortest round-trip)' % (f, noise))
    for p in problems:
        print('FAIL: ' + p)
    print('%d writer file(s), %d documented columns, %d documented keys: %d problem(s)'
          % (len(files), len(tables['column']), len(tables['key']), len(problems)))
    sys.exit(1 if problems else 0)


if __name__ == '__main__':
    main()
