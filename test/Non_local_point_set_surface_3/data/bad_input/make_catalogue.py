#!/usr/bin/env python3
# Copyright (c) 2026 The NLPSS package authors.
# SPDX-License-Identifier: GPL-3.0-or-later
#
# Regenerates the bad-input catalogue (the files of this directory are committed; this script
# documents how they were made and is deterministic). What each file gets from the library and
# from the driver: the user manual, section "Bad Input"
# (doc/Non_local_point_set_surface_3/Non_local_point_set_surface_3.txt).
#   python3 make_catalogue.py [DIR]
import math
import os
import random
import struct
import sys

D = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))


def write(name, data):
    with open(os.path.join(D, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def xyz(pts):  # x y z nx ny nz per line (CGAL reads 6 columns as point + normal)
    return "".join(" ".join(repr(float(c)) for c in p) + "\n" for p in pts)


def ply_binary(pts, count=None):
    n = len(pts) if count is None else count
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % n +
         "".join("property double %s\n" % c for c in ("x", "y", "z", "nx", "ny", "nz")) + "end_header\n")
    return h.encode() + b"".join(struct.pack("<6d", *p) for p in pts)


def sphere(n, r=1.0, c=(0.0, 0.0, 0.0)):  # Fibonacci points with exact normals
    out = []
    g = math.pi * (3 - math.sqrt(5))
    for i in range(n):
        z = 1 - 2 * (i + 0.5) / n
        s = math.sqrt(1 - z * z)
        x, y = s * math.cos(g * i), s * math.sin(g * i)
        out.append((c[0] + r * x, c[1] + r * y, c[2] + r * z, x, y, z))
    return out


rng = random.Random(8)
write("empty.ply", b"")
write("empty.xyz", b"")
write("header_only.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n")
write("one_point.xyz", xyz([(0, 0, 0, 0, 0, 1)]))
write("two_points.xyz", xyz([(0, 0, 0, 0, 0, 1), (1, 0, 0, 0, 0, 1)]))
write("three_points.xyz", xyz([(0, 0, 0, 0, 0, 1), (1, 0, 0, 0, 0, 1), (0, 1, 0, 0, 0, 1)]))
ring = [(math.cos(0.3 * i), math.sin(0.3 * i), 0.01 * i, math.cos(0.3 * i), math.sin(0.3 * i), 0) for i in range(50)]
write("nan.xyz", xyz(ring) + "nan 0 0 0 0 1\n")
write("inf.xyz", xyz(ring) + "inf 0 0 0 0 1\n")
write("nan.ply", ply_binary(ring + [(float("nan"), 0, 0, 0, 0, 1)]))
write("inf.ply", ply_binary(ring[:25] + [(0, float("inf"), 0, 0, 0, 1)] + ring[25:]))
write("same_point.xyz", xyz([(1, 2, 3, 0, 0, 1)] * 50))
write("collinear.xyz", xyz([(0.1 * i, 0.2 * i, -0.1 * i, 0, 1, 2) for i in range(50)]))
good = ply_binary(sphere(200))
body = good.index(b"end_header\n") + 11
write("truncated_binary.ply", good[:body + (len(good) - body) // 3])
write("lying_header.ply", "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n" + "".join("%d %d %d\n" % (i, i * i % 7, i % 3) for i in range(10)))
# The header announces 40 vertices, the body holds 200: the reader takes the 40 announced.
write("lying_header_short.ply", ply_binary(sphere(200), count=40))
# A property before any element: CGAL 5.5's PLY reader calls back() on an empty vector (found
# by the fuzzer; its raw input is fuzz/ply_property_before_element).
write("property_before_element.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 3\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n1 1 1\n2 4 2\n")
# An element with items but no properties: CGAL 5.5's PLY reader outputs one default point per
# item without reading a byte, so a header claiming 5.5e12 vertices exhausts memory (found by the
# fuzzer; its raw input is fuzz/ply_element_without_properties).
write("element_without_properties.ply", "ply\nformat ascii 1.0\nelement vertex 5555555555555\nend_header\n0 0 0\n")
# A vertex element without x, y, z: CGAL 5.5's reader returns its 10 items as points at the origin.
write("vertex_without_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 10\nproperty float intensity\nend_header\n" +
      "".join("%d\n" % i for i in range(10)))
# Found by the fuzzer (raw input fuzz/xyz_near_line_far_outlier without its first byte): 89
# samples on a line, one beside it, one 9000 away; its projection onto the fit extrapolates.
rnd = bytes(rng.getrandbits(8) for _ in range(1024))
for e in ("ply", "xyz", "off"):
    write("random_bytes." + e, rnd)
write("zero_normals.ply", ply_binary([p[:3] + (0, 0, 0) for p in sphere(200)]))
write("coplanar.ply", ply_binary([(x / 20 + 0.01 * rng.random(), y / 20 + 0.01 * rng.random(), 0.5, 0, 0, 1)
                                  for x in range(20) for y in range(20)]))
s = sphere(300)
write("partly_duplicated.ply", ply_binary(s + s[:150]))
write("sphere_1e12.ply", ply_binary([(1e12 * p[0], 1e12 * p[1], 1e12 * p[2]) + p[3:] for p in sphere(300)]))
write("sphere_1e-12.ply", ply_binary([(1e-12 * p[0], 1e-12 * p[1], 1e-12 * p[2]) + p[3:] for p in sphere(300)]))
# Half of the normals flipped at random (a separate generator: the files above stay as they were).
flip = random.Random(16)
s = sphere(400)
for i in flip.sample(range(len(s)), len(s) // 2):
    s[i] = s[i][:3] + tuple(-c for c in s[i][3:])
write("flipped_normals.ply", ply_binary(s))
