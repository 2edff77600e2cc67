#!/usr/bin/env python3
"""Writes the collision meshes of rearrange_arm6 (closed OBJ boxes and cylinders, in metres, in
each link's frame as the URDF places them). Run from any directory: python3 make_meshes.py."""
import math
import pathlib

HERE = pathlib.Path(__file__).resolve().parent
SEGMENTS = 16  # sides of a cylinder: within 2 % of the true radius, few triangles to test


def write(name, vertices, faces):
    lines = [f"# {name}: written by make_meshes.py"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in face) for face in faces]
    (HERE / f"{name}.obj").write_text("\n".join(lines) + "\n")


def box(name, size, center=(0.0, 0.0, 0.0)):
    sx, sy, sz = (s / 2 for s in size)
    cx, cy, cz = center
    vertices = [(cx + x, cy + y, cz + z) for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)]
    # Outward-facing quads, split into triangles.
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    write(name, vertices, [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))])


def cylinder(name, radius, z0, z1, axis="z"):
    """A cylinder from z0 to z1 along `axis` through the origin."""
    ring = [(radius * math.cos(2 * math.pi * k / SEGMENTS), radius * math.sin(2 * math.pi * k / SEGMENTS))
            for k in range(SEGMENTS)]
    local = [(u, v, z) for z in (z0, z1) for u, v in ring] + [(0, 0, z0), (0, 0, z1)]
    order = {"z": lambda u, v, w: (u, v, w), "y": lambda u, v, w: (u, w, v)}[axis]
    vertices = [order(*p) for p in local]
    n, bottom, top = SEGMENTS, 2 * SEGMENTS, 2 * SEGMENTS + 1
    faces = []
    for k in range(n):
        a, b = k, (k + 1) % n
        faces += [(a, b, n + b), (a, n + b, n + a), (bottom, b, a), (top, n + a, n + b)]
    write(name, vertices, faces)


cylinder("base", 0.07, 0.0, 0.12)
cylinder("shoulder", 0.06, 0.0, 0.13)
cylinder("upper_arm", 0.05, 0.0, 0.35)
cylinder("forearm", 0.04, 0.0, 0.20)
cylinder("wrist_1", 0.035, 0.0, 0.07)
cylinder("wrist_2", 0.035, -0.035, 0.035, axis="y")
cylinder("flange", 0.03, 0.035, 0.055)
box("hand", (0.05, 0.13, 0.04), (0.0, 0.0, 0.02))
box("finger", (0.02, 0.01, 0.06), (0.0, 0.0, 0.03))
