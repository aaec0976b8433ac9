#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
#   experiments/normal-bins-compare.py BASE/results.json OTHER/results.json
# Compare two normal-bins protocol runs (same config but max_evaluations):
# per (method label, mesh): strength, MRMS, unreached bits, mean BER over the
# five families, resampling, all; and per attack level the largest paired rise.
import json, sys, collections
def load(p):
    d = json.load(open(p))
    return {c['id']: c for c in d['cells'] if c.get('error') is None}
a, b = load(sys.argv[1]), load(sys.argv[2])
five = ('noise', 'gnoise', 'smooth', 'quantize', 'simplify', 'subdivide')
resam = ('simplify', 'simplify-lt', 'cluster', 'remesh')
def fam(c, names):
    v = [x['ber'] for x in c['attacks'] if x['attack'] in names]
    return sum(v) / len(v)
def alls(c):
    v = [x['ber'] for x in c['attacks'] if x['attack'] not in ('none', 'similarity', 'reorder')]
    return sum(v) / len(v)
groups = collections.defaultdict(list)
for i in a:
    if i in b:
        groups[i.rsplit('__t', 1)[0]].append(i)
print('| method, mesh | strength | MRMS % | unreached | five families | resampling | all |')
print('|---|---|---|---|---|---|---|')
worst = []
for g, ids in sorted(groups.items()):
    def m(f, run):
        return sum(f(run[i]) for i in ids) / len(ids)
    row = [g.replace('__', ' ').replace('_off', '').replace(' geometric', '')]
    for f, fmt in ((lambda c: c['strength'], '%.3f'), (lambda c: c['mrms_percent'], '%.4f'),
                   (lambda c: c['unreached_bits'], '%.1f'), (lambda c: fam(c, five), '%.3f'),
                   (lambda c: fam(c, resam), '%.3f'), (alls, '%.3f')):
        row.append((fmt + ' → ' + fmt) % (m(f, a), m(f, b)))
    print('| ' + ' | '.join(row) + ' |')
    lv = collections.defaultdict(lambda: [0.0, 0.0])
    for i in ids:
        for x, y in zip(a[i]['attacks'], b[i]['attacks']):
            k = x['attack'] + ':' + x['level']
            lv[k][0] += x['ber'] / len(ids)
            lv[k][1] += y['ber'] / len(ids)
    for k, (x, y) in lv.items():
        worst.append((y - x, g, k, x, y))
worst.sort(reverse=True)
print('\nLargest rises of a mean BER at one attack level (of %d):' % len(worst))
for d, g, k, x, y in worst[:8]:
    print('  %s %s: %.3f -> %.3f (%+.3f)' % (g, k, x, y, d))
print('Largest falls:')
for d, g, k, x, y in worst[-4:]:
    print('  %s %s: %.3f -> %.3f (%+.3f)' % (g, k, x, y, d))
