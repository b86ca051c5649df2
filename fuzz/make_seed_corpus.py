#!/usr/bin/python3
"""Writes the seed corpus of fuzz/triangle_fuzz.cpp (see its decoding comment).
Run with Debian's /usr/bin/python3 (standard library only): fuzz/make_seed_corpus.py"""
import os
import struct

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "triangle")
os.makedirs(here, exist_ok=True)

def raw(name, double, coords, two=False):
    head = (1 if double else 0) | (4 if two else 0)
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(here, name), "wb").write(bytes([head]) + body)

def structured(name, double, cls, seed, index, steps=(0,) * 6):
    head = (1 if double else 0) | 2
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<6b", *steps)
    open(os.path.join(here, name), "wb").write(bytes([head]) + body)

inf, nan = float("inf"), float("nan")
tri = [0, 0, 0, 1, 0, 0, 0, 1, 0]
for double in (False, True):
    s = "double" if double else "float"
    raw(f"raw_interior_{s}", double, [0.25, 0.25, -1, 0, 0, 1] + tri)
    raw(f"raw_on_edge_{s}", double, [0.5, 0, -1, 0, 0, 1] + tri)
    raw(f"raw_on_vertex_{s}", double, [0, 0, -1, 0, 0, 1] + tri)
    raw(f"raw_coplanar_{s}", double, [-1, 0.25, 0, 1, 0, 0] + tri)
    raw(f"raw_parallel_{s}", double, [-1, 0.25, 1, 1, 0, 0] + tri)
    raw(f"raw_origin_on_triangle_{s}", double, [0.25, 0.25, 0, 0, 0, 1] + tri)
    raw(f"raw_degenerate_{s}", double, [0.25, 0.25, -1, 0, 0, 1, 0, 0, 0, 1, 1, 1, 2, 2, 2])
    raw(f"raw_zero_direction_{s}", double, [0.25, 0.25, 0, 0, 0, 0] + tri)
    raw(f"raw_nan_{s}", double, [nan, 0, -1, 0, 0, 1] + tri)
    raw(f"raw_inf_{s}", double, [0.25, 0.25, -1, 0, 0, inf] + tri)
    raw(f"raw_subnormal_{s}", double, [1e-310 if double else 1e-40, 0, -1, 0, 0, 1] + tri)
    raw(f"raw_huge_{s}", double, [0.25, 0.25, -1e300 if double else -1e38, 0, 0, 1] + tri)
    raw(f"raw_shared_edge_{s}", double,
        [0.5, 0, -1, 0, 0, 1] + tri + [1, 0, 0, 0, 0, 0, 0.5, -1, 0.5], two=True)
    for cls in range(7):
        for index in (0, 1, 2):
            structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0))

# Sphere: ray origin, direction, centre, radius (see fuzz/sphere_fuzz.cpp).
sphere_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "sphere")
os.makedirs(sphere_dir, exist_ok=True)

def sphere_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(sphere_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def sphere_structured(name, double, cls, seed, index, steps=(0,) * 7):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<7b", *steps)
    open(os.path.join(sphere_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

for double in (False, True):
    s = "double" if double else "float"
    sphere_raw(f"raw_hit_{s}", double, [0, 0, -2, 0, 0, 1, 0, 0, 0, 1])
    sphere_raw(f"raw_inside_{s}", double, [0, 0, 0, 0, 0, 1, 0, 0, 0, 1])
    sphere_raw(f"raw_tangent_{s}", double, [0, 1, -2, 0, 0, 1, 0, 0, 0, 1])
    sphere_raw(f"raw_on_surface_{s}", double, [3, 4, 0, -1, 0, 0, 0, 0, 0, 5])
    sphere_raw(f"raw_behind_{s}", double, [0, 0, 2, 0, 0, 1, 0, 0, 0, 1])
    sphere_raw(f"raw_zero_radius_{s}", double, [0, 0, -2, 0, 0, 1, 0, 0, 0, 0])
    sphere_raw(f"raw_zero_direction_{s}", double, [0, 0, -2, 0, 0, 0, 0, 0, 0, 1])
    sphere_raw(f"raw_far_{s}", double, [0, 0, -1e7, 0, 0, 1, 0, 0, 0, 1])
    sphere_raw(f"raw_huge_{s}", double, [0, 0, -1e300 if double else -1e38, 0, 0, 1, 0, 0, 0, 1])
    sphere_raw(f"raw_subnormal_{s}", double, [0, 0, -2e-310 if double else -2e-40, 0, 0, 1, 0, 0, 0, 1e-310 if double else 1e-40])
    sphere_raw(f"raw_nan_{s}", double, [nan, 0, -2, 0, 0, 1, 0, 0, 0, 1])
    for cls in range(5):
        for index in (0, 1, 2):
            sphere_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        sphere_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0, -1))
