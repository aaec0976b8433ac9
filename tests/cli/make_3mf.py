#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# A 3MF model made of two OFF meshes, for the asset tests:
#   make_3mf.py A.off B.off OUT.3mf
# Two mesh objects with names and part numbers, base materials (a
# triangle-level pid/p1 split), a components object placing mesh B twice
# (one scaled), three build items with transforms, metadata.
import sys
import zipfile

CONTENT_TYPES = ('<?xml version="1.0" encoding="UTF-8"?>\n<Types xmlns="http://schemas.openxmlformats.org/'
                 'package/2006/content-types"><Default Extension="rels" ContentType="application/vnd.'
                 'openxmlformats-package.relationships+xml"/><Default Extension="model" ContentType='
                 '"application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>')
RELS = ('<?xml version="1.0" encoding="UTF-8"?>\n<Relationships xmlns="http://schemas.openxmlformats.org/'
        'package/2006/relationships"><Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://'
        'schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')


def read_off(path):
    w = open(path).read().split()
    nv, nf = int(w[1]), int(w[2])
    v = [w[4 + 3 * i:7 + 3 * i] for i in range(nv)]
    p, f = 4 + 3 * nv, []
    for _ in range(nf):
        k = int(w[p])
        f.append(w[p + 1:p + 1 + k])
        p += 1 + k
    return v, f


def mesh(oid, name, part, v, f, materials):
    out = [f'<object id="{oid}" type="model" name="{name}" partnumber="{part}" pid="1" pindex="0"><mesh><vertices>']
    out += [f'<vertex x="{x}" y="{y}" z="{z}"/>' for x, y, z in v]
    out.append('</vertices><triangles>')
    for i, t in enumerate(f):
        extra = f' pid="1" p1="{1 if i % 3 == 0 else 0}"' if materials else ''
        out.append(f'<triangle v1="{t[0]}" v2="{t[1]}" v3="{t[2]}"{extra}/>')
    out.append('</triangles></mesh></object>')
    return ''.join(out)


def main():
    va, fa = read_off(sys.argv[1])
    vb, fb = read_off(sys.argv[2])
    model = ('<?xml version="1.0" encoding="UTF-8"?>\n<model unit="millimeter" xml:lang="en-US" '
             'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
             '<metadata name="Title">a part and two bolts</metadata><metadata name="Designer">the tests</metadata>'
             '<resources><basematerials id="1"><base name="painted" displaycolor="#C03020FF"/>'
             '<base name="steel" displaycolor="#A0A0B0FF"/></basematerials>' +
             mesh(2, 'part', 'P-100', va, fa, True) + mesh(3, 'bolt', 'B-7', vb, fb, False) +
             '<object id="4" type="model" name="bolts"><components>'
             '<component objectid="3" transform="1 0 0 0 1 0 0 0 1 3 0 0"/>'
             '<component objectid="3" transform="0 1 0 -1 0 0 0 0 1.5 -3 0 0"/></components></object>'
             '</resources><build><item objectid="2" transform="2 0 0 0 2 0 0 0 2 0 0 1"/>'
             '<item objectid="4" transform="0.70710678 0.70710678 0 -0.70710678 0.70710678 0 0 0 1 1 -2 0.5"/>'
             '<item objectid="3" partnumber="spare"/></build></model>')
    with zipfile.ZipFile(sys.argv[3], 'w', zipfile.ZIP_DEFLATED) as z:
        z.writestr('[Content_Types].xml', CONTENT_TYPES)
        z.writestr('_rels/.rels', RELS)
        z.writestr('3D/3dmodel.model', model)


main()
