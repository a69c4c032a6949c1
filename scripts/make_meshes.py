#!/usr/bin/env python3
"""Writes the example meshes in scenes/meshes/ (jar.obj, ball.obj).

The OBJ files are committed; this script documents how they were made and regenerates them
byte for byte (`python3 scripts/make_meshes.py`). Both meshes are closed and outward-facing
(counter-clockwise seen from outside), which sph_core::mesh requires of solids and fluid volumes.
"""

import math
import os

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "meshes")


def signed_volume(vertices, triangles):
    total = 0.0
    for a, b, c in triangles:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = vertices[a], vertices[b], vertices[c]
        total += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
    return total / 6.0


def write(name, header, vertices, triangles):
    assert signed_volume(vertices, triangles) > 0.0, f"{name} must face outward"
    with open(os.path.join(OUT, name), "w", newline="\n") as f:
        for line in header:
            f.write(f"# {line}\n")
        f.write(f"# {len(vertices)} vertices, {len(triangles)} triangles\n")
        for x, y, z in vertices:
            f.write(f"v {x:.9g} {y:.9g} {z:.9g}\n")
        for a, b, c in triangles:
            f.write(f"f {a + 1} {b + 1} {c + 1}\n")


def jar(radius=0.10, height=0.20, segments=48):
    # 0: bottom centre, 1: lid centre, then the bottom ring and the top ring.
    vertices = [(0.0, 0.0, 0.0), (0.0, height, 0.0)]
    for y in (0.0, height):
        for i in range(segments):
            t = 2.0 * math.pi * i / segments
            vertices.append((radius * math.cos(t), y, radius * math.sin(t)))
    bottom = lambda i: 2 + i % segments
    top = lambda i: 2 + segments + i % segments
    triangles = []
    for i in range(segments):
        # Seen from below (-y) the bottom ring runs clockwise in (x, z), so (centre, i, i+1)
        # faces down; the lid is the mirror image.
        triangles.append((0, bottom(i), bottom(i + 1)))
        triangles.append((1, top(i + 1), top(i)))
        triangles.append((bottom(i), top(i), top(i + 1)))
        triangles.append((bottom(i), top(i + 1), bottom(i + 1)))
    return vertices, triangles


def icosphere(radius=0.05, subdivisions=3):
    p = (1.0 + math.sqrt(5.0)) / 2.0
    base = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p),
            (0, -1, -p), (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
    unit = []
    for v in base:
        n = math.sqrt(sum(c * c for c in v))
        unit.append(tuple(c / n for c in v))
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        midpoint = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                m = [(unit[a][k] + unit[b][k]) / 2.0 for k in range(3)]
                n = math.sqrt(sum(c * c for c in m))
                unit.append(tuple(c / n for c in m))
                midpoint[key] = len(unit) - 1
            return midpoint[key]

        next_faces = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            next_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = next_faces
    return [tuple(radius * c for c in v) for v in unit], faces


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    v, t = jar()
    write("jar.obj", ["A closed jar: cylinder of radius 0.10 m and height 0.20 m, axis +y, base centred at the",
                      "origin, 48 segments, flat bottom and flat lid. Units: metres. Closed and outward-facing",
                      "(a container: the fluid lives inside). Made by scripts/make_meshes.py."], v, t)
    v, t = icosphere()
    write("ball.obj", ["A ball: icosphere (subdivision 3) of radius 0.05 m centred at the origin, vertices on",
                       "the sphere. Units: metres. Closed and outward-facing. Made by scripts/make_meshes.py."], v, t)
