#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The kernel areas' dependencies, checked from the includes.

filters/kernels/CMakeLists.txt declares each area's library and the areas
it links (meshmark_kernel_area(AREA DEPENDS ...)). This check fails when
  - a file of an area includes a header of an area it does not declare;
  - the areas' includes form a cycle;
  - any file of the tree includes a kernel header without its area
    ("registration.h" instead of "geometry/registration.h").
It prints the graph it found. Run by CTest (layout.kernel_includes).
  python3 scripts/check-includes.py [ROOT]
"""
import collections
import os
import re
import subprocess
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
kernels = os.path.join(root, "filters", "kernels")
cmake = open(os.path.join(kernels, "CMakeLists.txt")).read()

declared = {}
for m in re.finditer(r"meshmark_kernel_area\((\w+)([^)]*)\)", cmake):
    area, rest = m.group(1), m.group(2)
    deps = re.search(r"DEPENDS((?:\s+\w+)*?)(?:\s+LIBS|\s*$)", rest)
    declared[area] = set(deps.group(1).split()) if deps else set()
# The CGAL wrappers: their own libraries, declared by their link lines.
cgal = set(re.findall(r"meshmark_kernel_(\w+)", " ".join(
    re.findall(r"target_link_libraries\(meshmark_cgal[^)]*\)", cmake))))
declared["cgal"] = cgal

areas = sorted(d for d in os.listdir(kernels) if os.path.isdir(os.path.join(kernels, d)))
problems = []
for a in areas:
    if a not in declared:
        problems.append(f"filters/kernels/{a}/ is not declared in filters/kernels/CMakeLists.txt")
header_area = {}
for a in areas:
    for f in os.listdir(os.path.join(kernels, a)):
        if f.endswith(".h"):
            header_area[f] = a

include = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
edges = collections.defaultdict(set)
for a in areas:
    for f in sorted(os.listdir(os.path.join(kernels, a))):
        path = os.path.join(kernels, a, f)
        for n, line in enumerate(open(path, errors="replace"), 1):
            m = include.match(line)
            if not m or "/" not in m.group(1):
                continue
            b, h = m.group(1).split("/", 1)
            if b not in header_area.values() or b == a:
                continue
            edges[a].add(b)
            if b not in declared.get(a, set()):
                problems.append(f"filters/kernels/{a}/{f}:{n} includes {m.group(1)}, but {a} "
                                f"does not declare {b} (filters/kernels/CMakeLists.txt)")

# Cycles between areas (from the includes).
state = {}
def visit(a, stack):
    state[a] = 1
    for b in sorted(edges[a]):
        if state.get(b) == 1:
            problems.append("a cycle between kernel areas: " + " -> ".join(stack[stack.index(b):] + [b]))
        elif b not in state:
            visit(b, stack + [b])
    state[a] = 2
for a in areas:
    if a not in state:
        visit(a, [a])

# Bare includes of kernel headers anywhere in the tree.
files = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard"],
                       capture_output=True, text=True, check=True).stdout.split()
bare = 0
for rel in files:
    if not rel.endswith((".cpp", ".h", ".cxx", ".in")):
        continue
    try:
        lines = open(os.path.join(root, rel), errors="replace").readlines()
    except OSError:
        continue
    for n, line in enumerate(lines, 1):
        m = include.match(line)
        if m and m.group(1) in header_area:
            bare += 1
            problems.append(f"{rel}:{n} includes {m.group(1)} without its area "
                            f"(\"{header_area[m.group(1)]}/{m.group(1)}\")")

for a in areas:
    print(f"{a:12s} -> {' '.join(sorted(edges[a])) or '(none)'}")
cycles = sum(1 for p in problems if p.startswith("a cycle"))
print(f"kernel areas: {len(areas)}, dependencies: {sum(len(v) for v in edges.values())}, "
      f"cycles: {cycles}, bare includes: {bare}")
for p in problems:
    print("FAIL: " + p, file=sys.stderr)
sys.exit(1 if problems else 0)
