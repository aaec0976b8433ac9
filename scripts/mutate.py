#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# An independent mutation fuzzer of the real command: mutates the committed
# seed files (fuzz/corpus/, every format), runs `meshmark info` on each and
# counts the outcomes. Anything but exit 0 or 3 (a signal, another code, a
# run over 30 s) is a finding, saved under OUT. Exit 1 if there was one.
#   scripts/mutate.py [--seed S] [--files N] [--out DIR] [--meshmark PATH]
import argparse, gzip, json, os, random, shutil, subprocess, sys, tempfile

here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument('--seed', type=int, default=1)
ap.add_argument('--files', type=int, default=3000)
ap.add_argument('--out', default=os.path.join(here, 'build', 'mutate-findings'))
ap.add_argument('--meshmark', default=os.path.join(here, 'build', 'bin', 'meshmark'))
a = ap.parse_args()
rng = random.Random(a.seed)
seeds = []
for fmt, ext in [('ply', '.ply'), ('vtk', '.vtk'), ('stl', '.stl'), ('vtp', '.vtp'),
                 ('obj', '.obj'), ('off', '.off'), ('js', '.js')]:
    d = os.path.join(here, 'fuzz', 'corpus', fmt)
    for f in sorted(os.listdir(d)):
        data = open(os.path.join(d, f), 'rb').read()
        seeds.append((ext, data))
        if ext in ('.ply', '.off'):
            seeds.append((ext + '.gz', gzip.compress(data, mtime=0)))

def mutate(b):
    b = bytearray(b)
    for _ in range(rng.randint(1, 8)):
        if not b:
            break
        i, op = rng.randrange(len(b)), rng.random()
        if op < 0.3:
            b[i] = rng.randrange(256)
        elif op < 0.45:
            del b[i:i + rng.randint(1, 64)]
        elif op < 0.6:
            b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
        elif op < 0.7:
            j = rng.randrange(len(b))
            b[i:i] = b[j:j + rng.randint(1, 200)]
        elif op < 0.8:
            b = b[:i]
        elif op < 0.9:
            b[i:i + 1] = rng.choice([b'4294967295', b'-1', b'2000000000', b'99999999999999999999',
                                     b'nan', b'inf', b'1e308'])
        else:
            b[i] ^= 1 << rng.randrange(8)
    return bytes(b)

os.makedirs(a.out, exist_ok=True)
work = tempfile.mkdtemp()
codes, findings = {}, []
for t in range(a.files):
    ext, data = rng.choice(seeds)
    if ext.endswith('.gz') and rng.random() < 0.5:
        data = gzip.compress(mutate(gzip.decompress(data)), mtime=0)
    else:
        data = mutate(data)
    f = os.path.join(work, 'm' + ext)
    open(f, 'wb').write(data)
    try:
        r = subprocess.run([a.meshmark, 'info', '-i', f, '--json'], capture_output=True, timeout=30)
        code = r.returncode
        if code == 0:
            json.loads(r.stdout)
    except subprocess.TimeoutExpired:
        code = 'hang'
    except ValueError:
        code = 'bad-json'
    codes[str(code)] = codes.get(str(code), 0) + 1
    if code not in (0, 3):
        findings.append(t)
        shutil.copy(f, os.path.join(a.out, 'finding-%d%s' % (t, ext)))
shutil.rmtree(work)
print(json.dumps({'files': a.files, 'seed': a.seed, 'outcomes': codes, 'findings': findings}))
sys.exit(1 if findings else 0)
