#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# A glTF 2.0 asset made of two OFF meshes, for the asset tests:
#   make_gltf.py A.off B.off OUT.glb|OUT.gltf
# A node hierarchy (a root turned and moved, a scaled child holding mesh A,
# mesh B instanced by two nodes), mesh A's POSITION and NORMAL interleaved
# in one bufferView (byteStride 24) with TEXCOORD_0 apart, mesh B split
# into two primitives sharing one POSITION accessor with two materials, a
# PBR material with a texture (an image's bytes, a sampler), a camera, an
# animation of the root's translation, extras and an extension. A .gltf
# keeps its buffer in OUT's stem + ".bin" and its image in "tex.png".
import json
import math
import os
import struct
import sys
import zlib


def read_off(path):
    w = open(path).read().split()
    nv, nf = int(w[1]), int(w[2])
    v = [tuple(float(x) for x in w[4 + 3 * i:7 + 3 * i]) for i in range(nv)]
    p, f = 4 + 3 * nv, []
    for _ in range(nf):
        k = int(w[p])
        f.append([int(x) for x in w[p + 1:p + 1 + k]])
        p += 1 + k
    return v, f


def normals(v, f):
    n = [[0.0, 0.0, 0.0] for _ in v]
    for a, b, c in f:
        u = [v[b][i] - v[a][i] for i in range(3)]
        w = [v[c][i] - v[a][i] for i in range(3)]
        x = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        for k in (a, b, c):
            for i in range(3):
                n[k][i] += x[i]
    out = []
    for x in n:
        l = math.sqrt(sum(c * c for c in x)) or 1.0
        out.append([c / l for c in x])
    return out


def main():
    a_off, b_off, out = sys.argv[1:4]
    va, fa = read_off(a_off)
    vb, fb = read_off(b_off)
    na = normals(va, fa)
    bin_ = bytearray()
    views, accessors = [], []

    def view(data, stride=None, target=None):
        while len(bin_) % 4:
            bin_.append(0)
        v = {'buffer': 0, 'byteOffset': len(bin_), 'byteLength': len(data)}
        if stride:
            v['byteStride'] = stride
        if target:
            v['target'] = target
        bin_.extend(data)
        views.append(v)
        return len(views) - 1

    def bounds(pts):
        return [min(p[i] for p in pts) for i in range(3)], [max(p[i] for p in pts) for i in range(3)]

    inter = b''.join(struct.pack('<6f', *p, *n) for p, n in zip(va, na))
    iv = view(inter, 24, 34962)
    f32 = lambda x: struct.unpack('<f', struct.pack('<f', x))[0]
    lo, hi = bounds([[f32(c) for c in p] for p in va])
    accessors.append({'bufferView': iv, 'byteOffset': 0, 'componentType': 5126, 'count': len(va), 'type': 'VEC3', 'min': lo, 'max': hi})
    accessors.append({'bufferView': iv, 'byteOffset': 12, 'componentType': 5126, 'count': len(va), 'type': 'VEC3'})
    uv = b''.join(struct.pack('<2f', p[0], p[1]) for p in va)
    accessors.append({'bufferView': view(uv, None, 34962), 'componentType': 5126, 'count': len(va), 'type': 'VEC2'})
    ia = b''.join(struct.pack('<3I', *t) for t in fa)
    accessors.append({'bufferView': view(ia, None, 34963), 'componentType': 5125, 'count': 3 * len(fa), 'type': 'SCALAR'})
    pb = b''.join(struct.pack('<3f', *p) for p in vb)
    lo, hi = bounds([[f32(c) for c in p] for p in vb])
    accessors.append({'bufferView': view(pb, None, 34962), 'componentType': 5126, 'count': len(vb), 'type': 'VEC3', 'min': lo, 'max': hi})
    half = len(fb) // 2
    for part in (fb[:half], fb[half:]):
        ib = b''.join(struct.pack('<3H', *t) for t in part)
        accessors.append({'bufferView': view(ib, None, 34963), 'componentType': 5123, 'count': 3 * len(part), 'type': 'SCALAR'})
    times = view(struct.pack('<2f', 0.0, 1.0))
    accessors.append({'bufferView': times, 'componentType': 5126, 'count': 2, 'type': 'SCALAR', 'min': [0.0], 'max': [1.0]})
    moves = view(struct.pack('<6f', 0, 0, 0, 0, 0.5, 0))
    accessors.append({'bufferView': moves, 'componentType': 5126, 'count': 2, 'type': 'VEC3'})
    def chunk(kind, data):
        return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data))
    # A 16 x 16 RGB checker: its bytes are kept as they are, never decoded.
    rows = b''.join(b'\0' + b''.join(bytes((255 * ((x + y) % 2), 128, 40)) for x in range(16)) for y in range(16))
    image = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 16, 16, 8, 2, 0, 0, 0)) +
             chunk(b'IDAT', zlib.compress(rows, 9)) + chunk(b'IEND', b''))
    doc = {
        'asset': {'version': '2.0', 'generator': 'MeshMark tests/cli/make_gltf.py', 'extras': {'owner': 'the tests'}},
        'extensionsUsed': ['KHR_materials_emissive_strength'],
        'scene': 0,
        'scenes': [{'name': 'the scene', 'nodes': [0]}],
        'nodes': [
            {'name': 'root', 'translation': [1.0, -2.0, 0.5], 'rotation': [0.0, 0.38268343, 0.0, 0.92387953], 'children': [1, 2, 3, 4]},
            {'name': 'part', 'scale': [2.0, 2.0, 2.0], 'mesh': 0},
            {'name': 'bolt 1', 'translation': [3.0, 0.0, 0.0], 'mesh': 1},
            {'name': 'bolt 2', 'matrix': [0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, -3.0, 0.0, 0.0, 1], 'mesh': 1},
            {'name': 'camera', 'translation': [0, 0, 10], 'camera': 0},
        ],
        'meshes': [
            {'name': 'part', 'primitives': [{'attributes': {'POSITION': 0, 'NORMAL': 1, 'TEXCOORD_0': 2}, 'indices': 3, 'material': 0}]},
            {'name': 'bolt', 'primitives': [{'attributes': {'POSITION': 4}, 'indices': 5, 'material': 1},
                                            {'attributes': {'POSITION': 4}, 'indices': 6, 'material': 2}]},
        ],
        'materials': [
            {'name': 'painted', 'pbrMetallicRoughness': {'baseColorTexture': {'index': 0}, 'metallicFactor': 0.25},
             'extensions': {'KHR_materials_emissive_strength': {'emissiveStrength': 2.0}}, 'emissiveFactor': [1, 0.5, 0]},
            {'name': 'steel', 'pbrMetallicRoughness': {'baseColorFactor': [0.6, 0.6, 0.65, 1.0], 'metallicFactor': 1.0}},
            {'name': 'rubber', 'pbrMetallicRoughness': {'baseColorFactor': [0.1, 0.1, 0.1, 1.0]}, 'doubleSided': True},
        ],
        'textures': [{'sampler': 0, 'source': 0}],
        'samplers': [{'magFilter': 9729, 'minFilter': 9987, 'wrapS': 33648}],
        'cameras': [{'type': 'perspective', 'perspective': {'yfov': 0.8, 'znear': 0.01}}],
        'animations': [{'channels': [{'sampler': 0, 'target': {'node': 0, 'path': 'translation'}}],
                        'samplers': [{'input': len(accessors) - 2, 'output': len(accessors) - 1}]}],
        'accessors': accessors,
        'bufferViews': views,
    }
    while len(bin_) % 4:
        bin_.append(0)
    if out.lower().endswith('.glb'):
        doc['images'] = [{'bufferView': view(image), 'mimeType': 'image/png'}]
        while len(bin_) % 4:
            bin_.append(0)
        doc['buffers'] = [{'byteLength': len(bin_)}]
        j = json.dumps(doc).encode()
        j += b' ' * (-len(j) % 4)
        total = 12 + 8 + len(j) + 8 + len(bin_)
        data = b'glTF' + struct.pack('<II', 2, total) + struct.pack('<II', len(j), 0x4E4F534A) + j
        data += struct.pack('<II', len(bin_), 0x004E4942) + bytes(bin_)
        open(out, 'wb').write(data)
    else:
        stem = os.path.splitext(os.path.basename(out))[0]
        folder = os.path.dirname(out)
        doc['images'] = [{'uri': 'tex.png'}]
        doc['buffers'] = [{'uri': stem + '.bin', 'byteLength': len(bin_)}]
        open(os.path.join(folder, stem + '.bin'), 'wb').write(bytes(bin_))
        open(os.path.join(folder, 'tex.png'), 'wb').write(image)
        open(out, 'w').write(json.dumps(doc, indent=2) + '\n')


main()
