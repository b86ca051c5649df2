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
    for cls in range(9):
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

# Cylinder: ray origin, direction, base, axis, radius (see fuzz/cylinder_fuzz.cpp).
cylinder_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "cylinder")
os.makedirs(cylinder_dir, exist_ok=True)

def cylinder_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(cylinder_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def cylinder_structured(name, double, cls, seed, index, steps=(0,) * 7):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<7b", *steps)
    open(os.path.join(cylinder_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

cyl = [0, 0, 0, 0, 0, 2, 1]  # base, axis, radius: |x, y| <= 1, 0 <= z <= 2
for double in (False, True):
    s = "double" if double else "float"
    cylinder_raw(f"raw_side_{s}", double, [-3, 0, 1, 1, 0, 0] + cyl)
    cylinder_raw(f"raw_cap_{s}", double, [0, 0, -1, 0, 0, 1] + cyl)
    cylinder_raw(f"raw_inside_{s}", double, [0, 0, 1, 1, 0, 0] + cyl)
    cylinder_raw(f"raw_above_{s}", double, [-3, 0, 3, 1, 0, 0] + cyl)
    cylinder_raw(f"raw_diagonal_past_{s}", double, [-3, 0, -3, 1, 0, 0.5] + cyl)
    cylinder_raw(f"raw_tangent_{s}", double, [1, -3, 1, 0, 1, 0] + cyl)
    cylinder_raw(f"raw_in_cap_plane_{s}", double, [-3, 0, 2, 1, 0, 0] + cyl)
    cylinder_raw(f"raw_on_side_surface_{s}", double, [1, 0, -1, 0, 0, 1] + cyl)
    cylinder_raw(f"raw_through_rim_{s}", double, [-2, 0, 3, 1, 0, -1] + cyl)
    cylinder_raw(f"raw_origin_on_cap_{s}", double, [0, 0, 0, 1, 0, 1] + cyl)
    cylinder_raw(f"raw_zero_axis_{s}", double, [-3, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1])
    cylinder_raw(f"raw_far_{s}", double, [-1e7, 0, 1, 1, 0, 0] + cyl)
    cylinder_raw(f"raw_huge_{s}", double, [-1e300 if double else -1e38, 0, 1, 1, 0, 0] + cyl)
    cylinder_raw(f"raw_subnormal_{s}", double, [-3e-310 if double else -3e-40, 0, 1e-310 if double else 1e-40, 1, 0, 0,
                                                 0, 0, 0, 0, 0, 2e-310 if double else 2e-40, 1e-310 if double else 1e-40])
    cylinder_raw(f"raw_nan_{s}", double, [nan, 0, 1, 1, 0, 0] + cyl)
    for cls in range(7):
        for index in (0, 1, 2):
            cylinder_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        cylinder_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0, -1))

# Plane and line (one target): ray origin, direction, plane normal, offset (see
# fuzz/plane_fuzz.cpp).
plane_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "plane")
os.makedirs(plane_dir, exist_ok=True)

def plane_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(plane_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def plane_structured(name, double, line, cls, seed, index, steps=(0,) * 7):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<7b", *steps)
    head = (1 if double else 0) | 2 | (4 if line else 0)
    open(os.path.join(plane_dir, name), "wb").write(bytes([head]) + body)

for double in (False, True):
    s = "double" if double else "float"
    plane_raw(f"raw_ahead_{s}", double, [0, 0, 0, 0, 0, 1, 0, 0, 1, 2])
    plane_raw(f"raw_behind_{s}", double, [0, 0, 0, 0, 0, -1, 0, 0, 1, 2])
    plane_raw(f"raw_parallel_{s}", double, [0, 0, 0, 1, 0, 0, 0, 0, 1, 2])
    plane_raw(f"raw_coplanar_{s}", double, [0, 0, 2, 1, 0, 0, 0, 0, 1, 2])
    plane_raw(f"raw_origin_in_plane_{s}", double, [0, 0, 2, 0, 1, 1, 0, 0, 1, 2])
    plane_raw(f"raw_zero_normal_{s}", double, [0, 0, 0, 0, 0, 1, 0, 0, 0, 2])
    plane_raw(f"raw_zero_direction_{s}", double, [0, 0, 0, 0, 0, 0, 0, 0, 1, 2])
    plane_raw(f"raw_nearly_parallel_{s}", double, [0, 0, 0, 1, 0, 2 ** -60, 0, 0, 1, 1])
    plane_raw(f"raw_t_overflow_{s}", double, [0, 0, 0, 0, 0, 2 ** -20, 0, 0, 1, 1e300 if double else 1e38])
    plane_raw(f"raw_t_underflow_{s}", double, [0, 0, 0, 0, 0, 2 ** 80, 0, 0, 1, 1e-300 if double else 1e-37])
    plane_raw(f"raw_subnormal_{s}", double, [0, 0, 0, 0, 0, 1e-310 if double else 1e-40, 0, 0, 1e-310 if double else 1e-40, 1])
    plane_raw(f"raw_nan_{s}", double, [nan, 0, 0, 0, 0, 1, 0, 0, 1, 2])
    for line in (False, True):
        f = "line" if line else "plane"
        for cls in range(4):
            for index in (0, 1, 2):
                plane_structured(f"structured_{f}_c{cls}_i{index}_{s}", double, line, cls, 1, index)
            plane_structured(f"structured_{f}_c{cls}_nudged_{s}", double, line, cls, 7, 3, (1, -1, 2, -2, 1, 0, -1))

# Quadric: ray origin, direction, then A..K (see fuzz/quadric_fuzz.cpp).
quadric_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "quadric")
os.makedirs(quadric_dir, exist_ok=True)

def quadric_raw(name, double, ray, coefficients):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in list(ray) + list(coefficients))
    open(os.path.join(quadric_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def quadric_structured(name, double, cls, seed, index, steps=(0,) * 16):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<16b", *steps)
    open(os.path.join(quadric_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

unit_sphere = [1, 1, 1, 0, 0, 0, 0, 0, 0, -1]
plane_z = [0, 0, 0, 0, 0, 0, 0, 0, 1, 0]
cone = [1, 1, -1, 0, 0, 0, 0, 0, 0, 0]
cylinder = [1, 1, 0, 0, 0, 0, 0, 0, 0, -1]
paraboloid = [1, 1, 0, 0, 0, 0, 0, 0, -1, 0]
for double in (False, True):
    s = "double" if double else "float"
    quadric_raw(f"raw_sphere_hit_{s}", double, [0, 0, -2, 0, 0, 1], unit_sphere)
    quadric_raw(f"raw_sphere_inside_{s}", double, [0, 0, 0, 0, 0, 1], unit_sphere)
    quadric_raw(f"raw_tangent_{s}", double, [0, 1, -2, 0, 0, 1], unit_sphere)
    quadric_raw(f"raw_origin_on_surface_{s}", double, [0, 0, -1, 0, 0, 1], unit_sphere)
    quadric_raw(f"raw_plane_linear_{s}", double, [0, 0, -2, 0, 0, 1], plane_z)
    quadric_raw(f"raw_plane_parallel_{s}", double, [0, 0, -2, 1, 0, 0], plane_z)
    quadric_raw(f"raw_ray_in_plane_{s}", double, [0, 0, 0, 1, 0, 0], plane_z)
    quadric_raw(f"raw_cone_generator_{s}", double, [0, 0, -1, 3, 4, 5], cone)
    quadric_raw(f"raw_cylinder_axis_{s}", double, [0, 0, 0, 0, 0, 1], cylinder)
    quadric_raw(f"raw_paraboloid_tiny_a_{s}", double, [0, 0, -1, 2.0 ** -40, 0, 1], paraboloid)
    quadric_raw(f"raw_zero_direction_{s}", double, [0, 0, -2, 0, 0, 0], unit_sphere)
    quadric_raw(f"raw_zero_quadric_{s}", double, [0, 0, -2, 0, 0, 1], [0] * 10)
    quadric_raw(f"raw_huge_{s}", double, [0, 0, -2, 0, 0, 1], [1e300 if double else 1e38] * 3 + [0] * 6 + [-1])
    quadric_raw(f"raw_subnormal_{s}", double, [0, 0, -2, 0, 0, 1], [1e-310 if double else 1e-40] * 3 + [0] * 6 + [-1e-310 if double else -1e-40])
    quadric_raw(f"raw_nan_{s}", double, [nan, 0, -2, 0, 0, 1], unit_sphere)
    for cls in range(6):
        for index in (0, 1, 2):
            quadric_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        quadric_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0, -1) + (1, 0) * 4 + (-1,))

# Convex polyhedron: face count, ray origin, direction, then per face normal and offset
# (see fuzz/convex_fuzz.cpp).
convex_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "convex")
os.makedirs(convex_dir, exist_ok=True)

def convex_raw(name, double, ray, faces):
    fmt = "<d" if double else "<f"
    coords = list(ray) + [x for f in faces for x in f]
    body = bytes([len(faces)]) + b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(convex_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def convex_structured(name, double, cls, seed, index, steps=(0,) * 7):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<7b", *steps)
    open(os.path.join(convex_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

unit_box = [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [-1, 0, 0, 1], [0, -1, 0, 1], [0, 0, -1, 1]]
for double in (False, True):
    s = "double" if double else "float"
    convex_raw(f"raw_enter_{s}", double, [-3, 0.25, 0.5, 1, 0, 0], unit_box)
    convex_raw(f"raw_inside_{s}", double, [0, 0, 0, 0, 0, 1], unit_box)
    convex_raw(f"raw_behind_{s}", double, [3, 0, 0, 1, 0, 0], unit_box)
    convex_raw(f"raw_parallel_outside_{s}", double, [-3, 2, 0, 1, 0, 0], unit_box)
    convex_raw(f"raw_coplanar_{s}", double, [-3, 1, 0, 1, 0, 0], unit_box)
    convex_raw(f"raw_edge_graze_{s}", double, [-2, 0, 0, 1, 0, 1], unit_box)
    convex_raw(f"raw_vertex_graze_{s}", double, [-2, 0, 2, 1, 1, -1], unit_box)
    convex_raw(f"raw_origin_on_face_{s}", double, [1, 0, 0, -1, 0, 0], unit_box)
    convex_raw(f"raw_unbounded_{s}", double, [0, 0, 0, 0, 0, -1], [[0, 0, 1, 1]])
    convex_raw(f"raw_empty_{s}", double, [0, 0, 0, 0, 0, 1], [[0, 0, 0, -1]])
    convex_raw(f"raw_no_faces_{s}", double, [0, 0, 0, 0, 0, 1], [])
    convex_raw(f"raw_zero_direction_{s}", double, [0, 0, 0, 0, 0, 0], unit_box)
    convex_raw(f"raw_nan_{s}", double, [nan, 0, 0, 1, 0, 0], unit_box)
    convex_raw(f"raw_inf_{s}", double, [-3, 0, 0, inf, 0, 0], unit_box)
    convex_raw(f"raw_subnormal_direction_{s}", double, [-3, 0, 0, 5e-324 if double else 1e-45, 0, 0], unit_box)
    convex_raw(f"raw_huge_{s}", double, [-1e300 if double else -1e38, 0, 0, 1, 0, 0], unit_box)
    for cls in range(7):
        for index in (0, 1, 2):
            convex_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        convex_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0, 1))

# Axis-aligned box: ray origin, direction, lo, hi (see fuzz/aabb_fuzz.cpp).
aabb_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "aabb")
os.makedirs(aabb_dir, exist_ok=True)

def aabb_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(aabb_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def aabb_structured(name, double, cls, seed, index, steps=(0,) * 12):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<12b", *steps)
    open(os.path.join(aabb_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

box = [-1, -1, -1, 1, 1, 1]
for double in (False, True):
    s = "double" if double else "float"
    aabb_raw(f"raw_enter_{s}", double, [-3, 0.25, 0.5, 1, 0, 0] + box)
    aabb_raw(f"raw_inside_{s}", double, [0, 0, 0, 0, 0, 1] + box)
    aabb_raw(f"raw_behind_{s}", double, [3, 0, 0, 1, 0, 0] + box)
    aabb_raw(f"raw_parallel_outside_{s}", double, [-3, 2, 0, 1, 0, 0] + box)
    aabb_raw(f"raw_in_slab_plane_{s}", double, [-3, 1, 0, 1, 0, 0] + box)
    aabb_raw(f"raw_in_slab_plane_negative_zero_{s}", double, [-3, 1, 0, 1, -0.0, 0] + box)
    aabb_raw(f"raw_edge_touch_{s}", double, [-2, 0, 1, 1, 0, -1] + box)
    aabb_raw(f"raw_vertex_touch_{s}", double, [-2, 1, 1, 1, 0, 0] + box)
    aabb_raw(f"raw_origin_on_face_{s}", double, [1, 0, 0, -1, 0, 0] + box)
    aabb_raw(f"raw_flat_box_{s}", double, [0, 0, -1, 0, 0, 1, -1, -1, 0, 1, 1, 0])
    aabb_raw(f"raw_empty_box_{s}", double, [-3, 0, 0, 1, 0, 0, 1, 1, 1, -1, -1, -1])
    aabb_raw(f"raw_zero_direction_{s}", double, [-3, 0, 0, 0, 0, 0] + box)
    aabb_raw(f"raw_nan_{s}", double, [nan, 0, 0, 1, 0, 0] + box)
    aabb_raw(f"raw_subnormal_direction_{s}", double, [-3, 0, 0, 5e-324 if double else 1e-45, 0, 0] + box)
    aabb_raw(f"raw_huge_{s}", double, [-1e300 if double else -1e38, 0, 0, 1, 0, 0] + box)
    for cls in range(6):
        for index in (0, 1, 2):
            aabb_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        aabb_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0, 1, 0, -1, 0, 1, 0))

# Bounding sphere (the closed ball): ray origin, direction, centre, radius (see
# fuzz/bsphere_fuzz.cpp).
bsphere_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "bsphere")
os.makedirs(bsphere_dir, exist_ok=True)

def bsphere_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(bsphere_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def bsphere_structured(name, double, cls, seed, index, steps=(0,) * 10):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<10b", *steps)
    open(os.path.join(bsphere_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

for double in (False, True):
    s = "double" if double else "float"
    bsphere_raw(f"raw_ahead_{s}", double, [0, 0, -2, 0, 0, 1, 0, 0, 0, 1])
    bsphere_raw(f"raw_inside_leaving_{s}", double, [0, 0, 0.5, 0, 0, 1, 0, 0, 0, 1])
    bsphere_raw(f"raw_tangent_{s}", double, [0, 1, -2, 0, 0, 1, 0, 0, 0, 1])
    bsphere_raw(f"raw_tangent_behind_{s}", double, [0, 1, 2, 0, 0, 1, 0, 0, 0, 1])
    bsphere_raw(f"raw_on_surface_leaving_{s}", double, [3, 4, 0, 3, 4, 0, 0, 0, 0, 5])
    bsphere_raw(f"raw_behind_{s}", double, [0, 0, 2, 0, 0, 1, 0, 0, 0, 1])
    bsphere_raw(f"raw_point_through_{s}", double, [1, 2, 3, -1, -2, -3, 0, 0, 0, 0])
    bsphere_raw(f"raw_point_behind_{s}", double, [1, 2, 3, 1, 2, 3, 0, 0, 0, 0])
    bsphere_raw(f"raw_point_origin_{s}", double, [0, 0, 0, 0, 0, 1, 0, 0, 0, -0.0])
    bsphere_raw(f"raw_zero_direction_{s}", double, [0, 0, -2, 0, 0, 0, 0, 0, 0, 1])
    bsphere_raw(f"raw_far_{s}", double, [0, 0, -1e7, 0, 0, 1, 0, 0, 0, 1])
    bsphere_raw(f"raw_huge_{s}", double, [0, 0, -1e300 if double else -1e38, 0, 0, 1, 0, 0, 0, 1])
    bsphere_raw(f"raw_subnormal_{s}", double, [0, 0, -2e-310 if double else -2e-40, 0, 0, 1, 0, 0, 0, 1e-310 if double else 1e-40])
    bsphere_raw(f"raw_nan_{s}", double, [nan, 0, -2, 0, 0, 1, 0, 0, 0, 1])
    for cls in range(8):
        for index in (0, 1, 2):
            bsphere_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        bsphere_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0, -1, 1, 2, -1))

# Oriented box: ray origin, direction, centre, three axes, half extents (fuzz/obb_fuzz.cpp).
obb_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "obb")
os.makedirs(obb_dir, exist_ok=True)

def obb_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(obb_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def obb_structured(name, double, cls, seed, index, steps=(0,) * 21):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<6b", *steps[:6]) + struct.pack("<15b", *steps[6:21])
    open(os.path.join(obb_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

# A box rotated by 45 degrees about z (axes rounded), centre (1, 0, 0), half extents 1.
r = 0.7071067811865476
rot = [1, 0, 0, r, r, 0, -r, r, 0, 0, 0, 1, 1, 1, 1]
ident = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1]
for double in (False, True):
    s = "double" if double else "float"
    obb_raw(f"raw_enter_{s}", double, [-3, 0.25, 0.5, 1, 0, 0] + rot)
    obb_raw(f"raw_inside_{s}", double, [1, 0, 0, 0, 0, 1] + rot)
    obb_raw(f"raw_behind_{s}", double, [5, 0, 0, 1, 0, 0] + rot)
    obb_raw(f"raw_face_plane_{s}", double, [-3, 1, 0, 1, 0, 0] + ident)
    obb_raw(f"raw_face_plane_negative_zero_{s}", double, [-3, 1, 0, 1, -0.0, 0] + ident)
    obb_raw(f"raw_edge_touch_{s}", double, [-2, 0, 1, 1, 0, -1] + ident)
    obb_raw(f"raw_flat_{s}", double, [0, 0, -1, 0, 0, 1] + ident[:12] + [1, 1, 0])
    obb_raw(f"raw_negative_half_{s}", double, [-3, 0, 0, 1, 0, 0] + ident[:12] + [-1, 1, 1])
    obb_raw(f"raw_dependent_axes_{s}", double, [-3, 0, 0, 1, 0, 0] + [0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 1, 1, 1])
    obb_raw(f"raw_zero_direction_{s}", double, [-3, 0, 0, 0, 0, 0] + rot)
    obb_raw(f"raw_nan_{s}", double, [nan, 0, 0, 1, 0, 0] + rot)
    obb_raw(f"raw_huge_{s}", double, [-1e300 if double else -1e38, 0, 0, 1, 0, 0] + rot)
    for cls in range(12):
        for index in (0, 1):
            obb_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        obb_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0) + (1, 0, -1) * 5)

# k-DOP: head bits 2-3 choose k (14, 18, 26, 26); ray origin, direction, then k / 2 (lo, hi)
# pairs (fuzz/kdop_fuzz.cpp).
kdop_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "kdop")
os.makedirs(kdop_dir, exist_ok=True)

def kdop_raw(name, double, k, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    head = (1 if double else 0) | ({14: 0, 18: 1, 26: 2}[k] << 2)
    open(os.path.join(kdop_dir, name), "wb").write(bytes([head]) + body)

def kdop_structured(name, double, cls, seed, index, steps=(0,) * 32):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<32b", *steps)
    open(os.path.join(kdop_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

# The tight k-DOP of the cube [-1, 1]^3: |x|, |y|, |z| <= 1, corner diagonals within 3,
# edge diagonals within 2.
def cube_dop(k):
    pairs = {14: [1, 1, 1, 3, 3, 3, 3], 18: [1, 1, 1, 2, 2, 2, 2, 2, 2], 26: [1, 1, 1] + [3] * 4 + [2] * 6}[k]
    out = []
    for h in pairs:
        out += [-h, h]
    return out
for double in (False, True):
    s = "double" if double else "float"
    for k in (14, 18, 26):
        kdop_raw(f"raw_enter_k{k}_{s}", double, k, [-3, 0.25, 0.5, 1, 0, 0] + cube_dop(k))
        kdop_raw(f"raw_inside_k{k}_{s}", double, k, [0, 0, 0, 0, 0, 1] + cube_dop(k))
        kdop_raw(f"raw_face_plane_k{k}_{s}", double, k, [-3, 1, 0, 1, 0, 0] + cube_dop(k))
        kdop_raw(f"raw_corner_k{k}_{s}", double, k, [-2, 2, 2, 1, -1, -1] + cube_dop(k))
        kdop_raw(f"raw_empty_k{k}_{s}", double, k, [-3, 0, 0, 1, 0, 0] + [1, -1] + cube_dop(k)[2:])
    kdop_raw(f"raw_nan_{s}", double, 26, [nan, 0, 0, 1, 0, 0] + cube_dop(26))
    kdop_raw(f"raw_zero_direction_{s}", double, 14, [-3, 0, 0, 0, 0, 0] + cube_dop(14))
    for cls in range(13):
        for index in (0, 1):
            kdop_structured(f"structured_c{cls}_i{index}_{s}", double, cls, 1, index)
        kdop_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0) + (1, 0) * 13)

# Bezier patch: ray origin, direction, then the 16 control points row by row
# (fuzz/bezier_fuzz.cpp). The dome: z = 1 on the four inner points.
bezier_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "bezier")
os.makedirs(bezier_dir, exist_ok=True)

def bezier_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(bezier_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def bezier_structured(name, double, cls, seed, index):
    body = struct.pack("<BIH", cls, seed, index) + bytes(54)
    open(os.path.join(bezier_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

dome = []
for i in range(4):
    for j in range(4):
        dome += [i, j, 1.0 if i in (1, 2) and j in (1, 2) else 0.0]
for double in (False, True):
    s = "double" if double else "float"
    bezier_raw(f"raw_dome_top_{s}", double, [1.5, 1.5, 5, 0, 0, -1] + dome)
    bezier_raw(f"raw_dome_edge_{s}", double, [3, 1.5, 5, 0, 0, -1] + dome)
    bezier_raw(f"raw_dome_beyond_{s}", double, [3.25, 1.5, 5, 0, 0, -1] + dome)
    bezier_raw(f"raw_ridge_twice_{s}", double, [-1, 1.5, 0.25, 1, 0, 0] + dome)
    bezier_raw(f"raw_zero_direction_{s}", double, [1.5, 1.5, 5, 0, 0, 0] + dome)
    bezier_raw(f"raw_nan_{s}", double, [nan, 1.5, 5, 0, 0, -1] + dome)
    bezier_raw(f"raw_short_{s}", double, [1.5, 1.5, 5, 0, 0, -1])
    for cls in range(9):
        bezier_structured(f"structured_c{cls}_{s}", double, cls, 1, cls)

# Bilinear patch: ray origin, direction, then the corners q00, q10, q01, q11
# (fuzz/bilinear_fuzz.cpp). The saddle z = u v and the twisted patch z = (1 - 2u)(1 - 2v).
bilinear_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "bilinear")
os.makedirs(bilinear_dir, exist_ok=True)

def bilinear_raw(name, double, coords):
    fmt = "<d" if double else "<f"
    body = b"".join(struct.pack(fmt, c) for c in coords)
    open(os.path.join(bilinear_dir, name), "wb").write(bytes([1 if double else 0]) + body)

def bilinear_structured(name, double, cls, seed, index, steps=(0,) * 18):
    body = struct.pack("<BIH", cls, seed, index) + struct.pack("<18b", *steps)
    open(os.path.join(bilinear_dir, name), "wb").write(bytes([(1 if double else 0) | 2]) + body)

saddle = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1]
twisted = [0, 0, 1, 1, 0, -1, 0, 1, -1, 1, 1, 1]
for double in (False, True):
    s = "double" if double else "float"
    bilinear_raw(f"raw_saddle_centre_{s}", double, [0.5, 0.5, 5, 0, 0, -1] + saddle)
    bilinear_raw(f"raw_saddle_edge_{s}", double, [1, 0.5, 5, 0, 0, -1] + saddle)
    bilinear_raw(f"raw_saddle_corner_{s}", double, [1, 1, 5, 0, 0, -1] + saddle)
    bilinear_raw(f"raw_saddle_beyond_{s}", double, [0.5, 1.5, 5, 0, 0, -1] + saddle)
    bilinear_raw(f"raw_saddle_tangent_{s}", double, [-0.5, 1.5, 0.25, 1, -1, 0] + saddle)
    bilinear_raw(f"raw_saddle_rule_line_{s}", double, [0.5, -1, -0.5, 0, 1, 0.5] + saddle)
    bilinear_raw(f"raw_origin_on_patch_{s}", double, [0.5, 0.5, 0.25, 0, 0, 1] + saddle)
    bilinear_raw(f"raw_twisted_twice_{s}", double, [-0.5, -0.5, 0.25, 1, 1, 0] + twisted)
    bilinear_raw(f"raw_collapsed_edge_{s}", double, [0, 0, 5, 0, 0, -1] + saddle[:3] + saddle[:3] + saddle[6:])
    bilinear_raw(f"raw_zero_direction_{s}", double, [0.5, 0.5, 5, 0, 0, 0] + saddle)
    bilinear_raw(f"raw_nan_{s}", double, [nan, 0.5, 5, 0, 0, -1] + saddle)
    bilinear_raw(f"raw_huge_{s}", double, [0.5, 0.5, 1e300 if double else 1e38, 0, 0, -1] + saddle)
    bilinear_raw(f"raw_short_{s}", double, [0.5, 0.5, 5, 0, 0, -1])
    for cls in range(11):
        bilinear_structured(f"structured_c{cls}_{s}", double, cls, 1, cls)
        bilinear_structured(f"structured_c{cls}_nudged_{s}", double, cls, 7, 3, (1, -1, 2, -2, 1, 0) + (1, 0) * 6)
