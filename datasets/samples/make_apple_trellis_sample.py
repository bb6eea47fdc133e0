#!/usr/bin/env python3
"""Generates apple-trellis-sample.pcd: a small synthetic trellis scene (apples, leaves, wires, a post).

The GUI opens it when started without a file. It is a static stand-in for the simulated orchard
(engine/sim), in the robot base frame (z up, metres). Deterministic: same seed, same bytes.
Usage: python3 make_apple_trellis_sample.py [OUT.pcd]
"""
import math
import random
import struct
import sys

rng = random.Random(20261214)
points = []  # (x, y, z, r, g, b)


def clamp8(v):
    return max(0, min(255, int(round(v))))


def add(x, y, z, r, g, b):
    points.append((x, y, z, clamp8(r), clamp8(g), clamp8(b)))


def apple(cx, cy, cz, radius, base):
    """Points on the camera-facing half of a slightly squashed sphere, with shading and a blush."""
    n = int(3000 * (radius / 0.04) ** 2)
    for _ in range(n):
        u, v = rng.uniform(-1.0, 1.0), rng.uniform(0.0, 2.0 * math.pi)
        s = math.sqrt(1.0 - u * u)
        nx, ny, nz = s * math.cos(v), s * math.sin(v), u
        if ny > 0.25:  # seen from -y
            continue
        x, y, z = cx + radius * nx, cy + radius * ny, cz + 0.92 * radius * nz
        shade = 0.55 + 0.45 * max(0.0, -ny * 0.7 + nz * 0.3)
        blush = 0.5 + 0.5 * math.sin(7.0 * nx + 5.0 * nz)
        r, g, b = base
        add(x, y, z, shade * (r + 30 * blush), shade * (g - 25 * blush), shade * b)


def leaf(cx, cy, cz):
    """A thin, oriented ellipse (the main occluder in a canopy)."""
    a, b = rng.uniform(0.03, 0.05), rng.uniform(0.012, 0.02)
    yaw, pitch = rng.uniform(0, math.pi), rng.uniform(-0.6, 0.6)
    tone = rng.uniform(0.7, 1.1)
    for _ in range(int(260 * a * b / 0.0006)):
        s, t = rng.uniform(-1, 1), rng.uniform(-1, 1)
        if s * s + t * t > 1.0:
            continue
        lx, lz = a * s, b * t
        x = cx + lx * math.cos(yaw)
        y = cy + lx * math.sin(yaw) * math.sin(pitch) + lz * 0.2
        z = cz + lz * math.cos(pitch)
        add(x, y, z, 60 * tone, 125 * tone, 45 * tone)


def cylinder(p0, p1, radius, color, density=60000):
    (x0, y0, z0), (x1, y1, z1) = p0, p1
    length = math.dist(p0, p1)
    for _ in range(int(density * length * radius)):
        t, a = rng.random(), rng.uniform(-math.pi, 0.0)
        x, y, z = x0 + t * (x1 - x0), y0 + t * (y1 - y0), z0 + t * (z1 - z0)
        if abs(z1 - z0) > abs(x1 - x0):  # vertical
            add(x + radius * math.cos(a), y + radius * math.sin(a), z, *color)
        else:
            add(x, y + radius * math.sin(a), z + radius * math.cos(a), *color)


# Ground (brown, textured) and a post with three wires.
for _ in range(9000):
    x, y = rng.uniform(-0.8, 0.8), rng.uniform(0.55, 1.1)
    g = rng.uniform(0.75, 1.0)
    add(x, y, rng.gauss(0.0, 0.003), 110 * g, 85 * g, 60 * g)
cylinder((-0.7, 0.75, 0.0), (-0.7, 0.75, 1.5), 0.04, (150, 120, 90), 90000)
for h in (0.5, 0.9, 1.3):
    cylinder((-0.7, 0.75, h), (0.75, 0.75, h), 0.003, (170, 170, 175), 900000)
# A leader branch and side branches.
cylinder((0.0, 0.78, 0.0), (0.0, 0.78, 1.45), 0.025, (95, 70, 50), 90000)
for h in (0.45, 0.85, 1.25):
    cylinder((-0.55, 0.77, h + 0.03), (0.6, 0.77, h + 0.03), 0.012, (95, 70, 50), 120000)
# Apples: singles and touching clusters, red, bicolour and green.
palette = [(200, 30, 25), (185, 60, 35), (150, 170, 60)]
apples = []
for h in (0.45, 0.85, 1.25):
    x = -0.5
    while x < 0.55:
        x += rng.uniform(0.12, 0.3)
        cluster = rng.choice([1, 1, 2, 3])
        r0 = rng.uniform(0.035, 0.045)
        for k in range(cluster):
            r = rng.uniform(0.035, 0.045)
            cx = x + k * (r0 + r) * 0.98
            apples.append((cx, 0.72, h - 0.06 - rng.uniform(0.0, 0.03), r))
            r0 = r
for cx, cy, cz, r in apples:
    apple(cx, cy, cz, r, rng.choice(palette))
# Leaves around the branches.
for _ in range(260):
    h = rng.choice((0.45, 0.85, 1.25)) + rng.uniform(-0.12, 0.15)
    leaf(rng.uniform(-0.6, 0.65), rng.uniform(0.66, 0.8), h)

out = sys.argv[1] if len(sys.argv) > 1 else "apple-trellis-sample.pcd"
with open(out, "wb") as f:
    header = (
        "# .PCD v0.7 - pomeseg synthetic apple trellis sample (base frame, z up, metres)\n"
        "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
        f"WIDTH {len(points)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(points)}\nDATA binary\n"
    )
    f.write(header.encode("ascii"))
    for x, y, z, r, g, b in points:
        f.write(struct.pack("<fffBBBB", x, y, z, b, g, r, 255))
print(f"{out}: {len(points)} points, {len(apples)} apples")
