#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# The deployment attacks' table of a bench run (issue 34): per method and
# attack level, the mean BER over every (mesh, trial) cell with its 95 %
# upper bound (normal approximation), the share of cells read exactly, and
# the worst mesh's mean; the unattacked round trip as the first row.
#   experiments/deployment-table.py RESULTS.json[.gz] | CELLS_DIR
import glob
import gzip
import json
import math
import os
import statistics
import sys


def cells(src):
    if os.path.isdir(src):
        return [json.load(open(f)) for f in sorted(glob.glob(os.path.join(src, '*.json')))]
    opener = gzip.open if src.endswith('.gz') else open
    return json.load(opener(src, 'rt'))['cells']


def main():
    rows = {}
    meshes = set()
    failed = 0
    for c in cells(sys.argv[1]):
        if 'attacks' not in c:
            failed += 1
            continue
        meshes.add(c['mesh'])
        for a in c['attacks']:
            if a.get('ber') is None:
                continue
            key = (c['method'], a['attack'], a['level'])
            rows.setdefault(key, {}).setdefault(c['mesh'], []).append(a['ber'])
    order = {'none': 0, 'draco': 1, 'meshopt-simplify': 2}
    print(f'{len(meshes)} meshes; {failed} cells failed (not counted)\n')
    print('| method | attack | level | cells | mean BER | 95 % upper bound | read exactly | worst mesh (its mean) |')
    print('|---|---|---|---|---|---|---|---|')
    for key in sorted(rows, key=lambda k: (k[0], order.get(k[1], 9), -float(k[2] or 0))):
        per = rows[key]
        bers = [b for v in per.values() for b in v]
        mean = statistics.fmean(bers)
        sd = statistics.pstdev(bers) if len(bers) > 1 else 0.0
        upper = mean + 1.96 * sd / math.sqrt(len(bers))
        exact = sum(1 for b in bers if b == 0) / len(bers)
        worst = max(per, key=lambda m: statistics.fmean(per[m]))
        method, attack, level = key
        print(f'| {method} | {attack} | {level or "-"} | {len(bers)} | {mean:.3f} | {upper:.3f} | {100 * exact:.0f} % | '
              f'{os.path.basename(worst)} ({statistics.fmean(per[worst]):.3f}) |')


main()
