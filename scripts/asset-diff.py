#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# A structural diff of an asset and its copy (docs/assets.md): prints what
# differs outside the vertex positions and normals, and exits 1 if anything
# does. Independent of MeshMark's code (the standard library only).
#   scripts/asset-diff.py ORIGINAL COPY [--json]
# glTF 2.0 (.gltf, .glb): the JSON must be equal but for the min/max of the
# POSITION, NORMAL and TANGENT accessors of triangle primitives and the uri of the buffers the copy rewrites; every
# buffer byte outside the POSITION, NORMAL and TANGENT elements of triangle
# primitives equal. OBJ: every line but v and vn equal, in order, and the
# same number of each. 3MF: the model XML equal as a tree (elements in
# order, attributes as values: numbers within lib3mf's 6 significant
# digits, UUIDs the original lacks ignored) but the vertices' coordinates,
# and the same number of vertices in each mesh.
import base64
import json
import math
import xml.etree.ElementTree as ET
import zipfile
import os
import struct
import sys
import urllib.parse


def load_gltf(path):
    data = open(path, 'rb').read()
    chunks = []
    if data[:4] == b'glTF':
        total = struct.unpack_from('<I', data, 8)[0]
        at = 12
        while at < total:
            n, t = struct.unpack_from('<II', data, at)
            chunks.append((t, data[at + 8:at + 8 + n]))
            at += 8 + n
        doc = json.loads(chunks[0][1].decode('utf-8'))
    else:
        doc = json.loads(data.decode('utf-8'))
    buffers = []
    folder = os.path.dirname(path)
    for i, b in enumerate(doc.get('buffers', [])):
        uri = b.get('uri')
        if uri is None:
            raw = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == 0x004E4942 else b''
        elif uri.startswith('data:'):
            raw = base64.b64decode(uri.split(',', 1)[1])
        else:
            raw = open(os.path.join(folder, urllib.parse.unquote(uri)), 'rb').read()
        buffers.append(bytearray(raw[:b['byteLength']]))
    return doc, buffers, chunks[2:]


SIZES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
COMPS = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4}


def element_ranges(doc, index):
    """(buffer, [(start, end)]) of an accessor's elements."""
    acc = doc['accessors'][index]
    if 'bufferView' not in acc:
        return None, []
    view = doc['bufferViews'][acc['bufferView']]
    size = SIZES[acc['componentType']] * COMPS[acc['type']]
    stride = view.get('byteStride', 0) or size
    start = view.get('byteOffset', 0) + acc.get('byteOffset', 0)
    return view['buffer'], [(start + i * stride, start + i * stride + size) for i in range(acc['count'])]


def diff_gltf(a_path, b_path):
    problems = []
    a, abuf, aother = load_gltf(a_path)
    b, bbuf, bother = load_gltf(b_path)
    marked = set()  # accessors whose elements may differ
    positions = set()
    for mesh in a.get('meshes', []):
        for prim in mesh.get('primitives', []):
            if prim.get('mode', 4) in (4, 5, 6) and 'POSITION' in prim.get('attributes', {}):
                positions.add(prim['attributes']['POSITION'])
                for k in ('POSITION', 'NORMAL', 'TANGENT'):
                    if k in prim['attributes']:
                        marked.add(prim['attributes'][k])
    a2, b2 = json.loads(json.dumps(a)), json.loads(json.dumps(b))
    for i in marked:
        for d in (a2, b2):
            d['accessors'][i].pop('min', None)
            d['accessors'][i].pop('max', None)
    for d in (a2, b2):
        for buf in d.get('buffers', []):
            buf.pop('uri', None)
    if a2 != b2:
        for key in sorted(set(a2) | set(b2)):
            if a2.get(key) != b2.get(key):
                problems.append(f'JSON "{key}" differs')
    if aother != bother:
        problems.append('other GLB chunks differ')
    if len(abuf) != len(bbuf):
        problems.append('a different number of buffers')
        return problems, 0
    free = [bytearray(len(x)) for x in abuf]  # 1 where a difference is allowed
    for i in marked:
        buf, ranges = element_ranges(a, i)
        for s, e in ranges:
            free[buf][s:e] = b'\x01' * (e - s)
    moved = 0
    for k, (x, y) in enumerate(zip(abuf, bbuf)):
        if len(x) != len(y):
            problems.append(f'buffer {k}: {len(x)} bytes, copy {len(y)}')
            continue
        bad = sum(1 for j in range(len(x)) if x[j] != y[j] and not free[k][j])
        moved += sum(1 for j in range(len(x)) if x[j] != y[j] and free[k][j])
        if bad:
            problems.append(f'buffer {k}: {bad} bytes differ outside positions and normals')
    return problems, moved


UUID = '{http://schemas.microsoft.com/3dmanufacturing/production/2015/06}UUID'


def same_value(x, y):
    if x == y:
        return True
    if x is None or y is None:
        return False
    xs, ys = x.split(), y.split()
    if len(xs) != len(ys):
        return False
    try:
        return all(math.isclose(float(a), float(b), rel_tol=1e-6, abs_tol=1e-9) for a, b in zip(xs, ys))
    except ValueError:
        return False


def diff_3mf(a_path, b_path):
    def model(path):
        with zipfile.ZipFile(path) as z:
            name = next(n for n in z.namelist() if n.lower().endswith('.model'))
            return ET.fromstring(z.read(name))
    problems, moved = [], 0

    def attrs(e, defaults):
        """The element's attributes, a triangle's property indices as the
        specification reads them (an object's pid and pindex by default;
        p2 and p3 default to p1)."""
        a = dict(e.attrib)
        if e.tag.endswith('}triangle') and defaults:
            a.setdefault('pid', defaults[0])
            a.setdefault('p1', defaults[1])
        if e.tag.endswith('}triangle') and 'p1' in a:
            a.setdefault('p2', a['p1'])
            a.setdefault('p3', a['p1'])
        return {k: v for k, v in a.items() if v is not None}

    def walk(x, y, where, defaults=None):
        nonlocal moved
        if x.tag.endswith('}object'):
            defaults = (x.get('pid'), x.get('pindex')) if x.get('pid') else None
        if x.tag != y.tag:
            problems.append(f'{where}: {x.tag} became {y.tag}')
            return
        if x.tag.endswith('}vertex'):
            moved += any(x.get(k) != y.get(k) for k in 'xyz')
            return
        ax, ay = attrs(x, defaults), attrs(y, defaults)
        for k in sorted(set(ax) | set(ay)):
            if k == UUID and k not in ax:
                continue
            if not same_value(ax.get(k), ay.get(k)):
                problems.append(f'{where}/{x.tag.split("}")[-1]}: {k} {ax.get(k)!r} became {ay.get(k)!r}')
        if (x.text or '').strip() != (y.text or '').strip():
            problems.append(f'{where}/{x.tag.split("}")[-1]}: text differs')
        if len(x) != len(y):
            problems.append(f'{where}/{x.tag.split("}")[-1]}: {len(x)} children became {len(y)}')
            return
        for i, (cx, cy) in enumerate(zip(x, y)):
            walk(cx, cy, f'{where}/{x.tag.split("}")[-1]}[{i}]', defaults)
    walk(model(a_path), model(b_path), '')
    return problems[:20], moved


def diff_obj(a_path, b_path):
    a = open(a_path, 'rb').read().split(b'\n')
    b = open(b_path, 'rb').read().split(b'\n')
    keep = lambda lines: [l for l in lines if not (l.startswith(b'v ') or l.startswith(b'vn '))]
    count = lambda lines, t: sum(1 for l in lines if l.startswith(t))
    problems = []
    if keep(a) != keep(b):
        problems.append('a line other than v or vn differs')
    for t in (b'v ', b'vn '):
        if count(a, t) != count(b, t):
            problems.append(f'{t.decode().strip()} lines: {count(a, t)} and {count(b, t)}')
    moved = sum(1 for x, y in zip(a, b) if x != y)
    return problems, moved


def main():
    args = [x for x in sys.argv[1:] if x != '--json']
    if len(args) != 2:
        print(__doc__ or 'usage: asset-diff.py ORIGINAL COPY [--json]', file=sys.stderr)
        return 2
    ext = args[0].lower().rsplit('.', 1)[-1]
    if ext in ('gltf', 'glb'):
        problems, moved = diff_gltf(*args)
    elif ext == 'obj':
        problems, moved = diff_obj(*args)
    elif ext == '3mf':
        problems, moved = diff_3mf(*args)
    else:
        print(f'asset-diff: {args[0]}: not a glTF, OBJ or 3MF file', file=sys.stderr)
        return 2
    if '--json' in sys.argv:
        print(json.dumps({'same_structure': not problems, 'problems': problems, 'changed': moved}))
    else:
        for p in problems:
            print(p)
        print(f'{"same structure" if not problems else "DIFFERENT"}; {moved} position/normal bytes or lines changed')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
