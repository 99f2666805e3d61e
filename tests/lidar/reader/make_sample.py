#!/usr/bin/env python3
"""Write a sample LiDAR scan in Sylva's output layout, independently of Sylva.

    python3 make_sample.py OUT_DIR [--count N] [--seed S]

Writes OUT_DIR/sample.las (LAS 1.4, point data record format 6, 49-byte
records with six Extra Bytes), OUT_DIR/sample.ply (binary_little_endian 1.0)
and OUT_DIR/expected.json (the values every point must decode to).

Standard library only (struct, random, json): the points are deterministic
for a given --count and --seed.
"""

import argparse
import json
import math
import os
import random
import struct

LAS_SCALE = (0.001, 0.001, 0.001)
LAS_OFFSET = (-250.0, -250.0, 100.0)

# name, LAS Extra Bytes data_type, struct code, description
EXTRA_BYTES = [
    ("tree_id", 5, "I", "tree index + 1, 0 = no tree"),
    ("species", 3, "H", "species index + 1, 0 = none"),
    ("sylva_class", 1, "B", "1 ground 2 trunk 3 branch 4 leaf"),
    ("normal_x", 9, "f", "surface normal x"),
    ("normal_y", 9, "f", "surface normal y"),
    ("normal_z", 9, "f", "surface normal z"),
]

# X Y Z intensity returns flags class user_data scan_angle source gps_time
POINT6 = struct.Struct("<iiiHBBBBhHd")
EXTRA = struct.Struct("<" + "".join(e[2] for e in EXTRA_BYTES))
RECORD_LENGTH = POINT6.size + EXTRA.size
assert POINT6.size == 30 and RECORD_LENGTH == 49

PLY_PROPERTIES = [
    ("float", "x"), ("float", "y"), ("float", "z"),
    ("float", "nx"), ("float", "ny"), ("float", "nz"),
    ("uchar", "red"), ("uchar", "green"), ("uchar", "blue"),
    ("ushort", "intensity"),
    ("uchar", "return_number"), ("uchar", "number_of_returns"),
    ("uchar", "classification"),
    ("uint", "tree_id"), ("ushort", "species"), ("uchar", "sylva_class"),
    ("double", "gps_time"),
]
PLY_CODES = {"float": "f", "double": "d", "uchar": "B", "ushort": "H", "uint": "I"}
PLY_VERTEX = struct.Struct("<" + "".join(PLY_CODES[t] for t, _ in PLY_PROPERTIES))
assert PLY_VERTEX.size == 47

# Sylva class -> colour written to the PLY
COLOURS = {1: (120, 96, 64), 2: (92, 64, 40), 3: (110, 80, 50), 4: (40, 140, 50)}


def f32(v):
    """The value a float32 field holds for v."""
    return struct.unpack("<f", struct.pack("<f", v))[0]


def make_points(count, seed):
    rng = random.Random(seed)
    trees = [(rng.uniform(-200, 200), rng.uniform(-200, 200), rng.randint(1, 4))
             for _ in range(12)]
    points = []
    for i in range(count):
        kind = i % 4  # 0 ground, 1 trunk, 2 branch, 3 foliage
        if kind == 0:
            x, y = rng.uniform(-240, 240), rng.uniform(-240, 240)
            z = 100.0 + 2.0 * math.sin(x / 30.0) + rng.uniform(-0.2, 0.2)
            n = (rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 1.0)
            tree_id, species, sylva_class = 0, 0, 1
        else:
            t = rng.randrange(len(trees))
            tx, ty, sp = trees[t]
            h = {1: rng.uniform(0, 6), 2: rng.uniform(4, 15), 3: rng.uniform(8, 25)}[kind]
            r = {1: 0.25, 2: rng.uniform(0.3, 3), 3: rng.uniform(1, 4)}[kind]
            a = rng.uniform(0, 2 * math.pi)
            x, y, z = tx + r * math.cos(a), ty + r * math.sin(a), 100.0 + h
            n = (math.cos(a), math.sin(a), rng.uniform(-0.5, 0.5))
            tree_id, species, sylva_class = t + 1, sp, kind + 1
        norm = math.sqrt(sum(c * c for c in n))
        normal = [f32(c / norm) for c in n]
        # quantise to the LAS grid: these are the coordinates both files carry
        ix = round((x - LAS_OFFSET[0]) / LAS_SCALE[0])
        iy = round((y - LAS_OFFSET[1]) / LAS_SCALE[1])
        iz = round((z - LAS_OFFSET[2]) / LAS_SCALE[2])
        nret = rng.randint(1, 5)
        ret = rng.randint(1, nret)
        if i == 1:          # the format-6 limits: 4-bit return fields
            nret, ret = 15, 15
        intensity = rng.randint(0, 65535)
        if i == 2:
            intensity = 65535
        if i == 3:
            intensity = 0
        if sylva_class == 1:
            asprs = 2
        else:
            hz = z - 100.0
            asprs = 3 if hz < 2 else (4 if hz < 5 else 5)
        # set the other bits of the flag byte so a reader that mixes them up shows it
        class_flags = rng.randint(0, 15)
        channel = rng.randint(0, 3)
        scan_dir = rng.randint(0, 1)
        edge = 1 if i % 97 == 0 else 0
        points.append({
            "ix": ix, "iy": iy, "iz": iz,
            "x": ix * LAS_SCALE[0] + LAS_OFFSET[0],
            "y": iy * LAS_SCALE[1] + LAS_OFFSET[1],
            "z": iz * LAS_SCALE[2] + LAS_OFFSET[2],
            "intensity": intensity,
            "return_number": ret,
            "number_of_returns": nret,
            "classification": asprs,
            "class_flags": class_flags,
            "scanner_channel": channel,
            "scan_direction": scan_dir,
            "edge_of_flight_line": edge,
            "user_data": i % 256,
            "scan_angle_raw": rng.randint(-15000, 15000),
            "point_source_id": 1 + i % 3,
            "gps_time": 1.4e9 + i * 0.000137 + rng.random() * 1e-6,
            "tree_id": tree_id,
            "species": species,
            "sylva_class": sylva_class,
            "normal": normal,
            "rgb": list(COLOURS[sylva_class]),
        })
    return points


def cstr(s, n):
    b = s.encode("ascii")
    assert len(b) <= n
    return b + b"\0" * (n - len(b))


def extra_bytes_vlr():
    payload = b""
    for name, dtype, _, desc in EXTRA_BYTES:
        d = (struct.pack("<HBB", 0, dtype, 0) + cstr(name, 32) + b"\0" * 4
             + b"\0" * (24 * 5) + cstr(desc, 32))
        assert len(d) == 192
        payload += d
    header = struct.pack("<H16sHH32s", 0, cstr("LASF_Spec", 16), 4, len(payload),
                         cstr("Extra Bytes", 32))
    assert len(header) == 54
    return header + payload


def write_las(path, points):
    vlr = extra_bytes_vlr()
    offset_to_points = 375 + len(vlr)
    xs = [p["x"] for p in points]
    ys = [p["y"] for p in points]
    zs = [p["z"] for p in points]
    by_return = [0] * 15
    for p in points:
        by_return[p["return_number"] - 1] += 1
    h = b"LASF"
    h += struct.pack("<HH", 0, 0x10)          # file source id, global encoding (WKT)
    h += b"\0" * 16                           # project GUID
    h += struct.pack("<BB", 1, 4)
    h += cstr("Sylva", 32) + cstr("Sylva 0.0.0-sample", 32)
    h += struct.pack("<HH", 1, 2024)          # creation day, year
    h += struct.pack("<HIIBH", 375, offset_to_points, 1, 6, RECORD_LENGTH)
    h += struct.pack("<I5I", 0, 0, 0, 0, 0, 0)  # legacy counts: 0 for format 6
    h += struct.pack("<3d", *LAS_SCALE) + struct.pack("<3d", *LAS_OFFSET)
    h += struct.pack("<6d", max(xs), min(xs), max(ys), min(ys), max(zs), min(zs))
    h += struct.pack("<QQI", 0, 0, 0)         # waveform, EVLR start, EVLR count
    h += struct.pack("<Q", len(points)) + struct.pack("<15Q", *by_return)
    assert len(h) == 375, len(h)
    with open(path, "wb") as f:
        f.write(h + vlr)
        for p in points:
            returns = p["return_number"] | (p["number_of_returns"] << 4)
            flags = (p["class_flags"] | (p["scanner_channel"] << 4)
                     | (p["scan_direction"] << 6) | (p["edge_of_flight_line"] << 7))
            f.write(POINT6.pack(p["ix"], p["iy"], p["iz"], p["intensity"], returns, flags,
                                p["classification"], p["user_data"], p["scan_angle_raw"],
                                p["point_source_id"], p["gps_time"]))
            f.write(EXTRA.pack(p["tree_id"], p["species"], p["sylva_class"], *p["normal"]))


def write_ply(path, points):
    head = ["ply", "format binary_little_endian 1.0", "comment Sylva 0.0.0-sample",
            "element vertex %d" % len(points)]
    head += ["property %s %s" % tn for tn in PLY_PROPERTIES]
    head += ["end_header"]
    with open(path, "wb") as f:
        f.write(("\n".join(head) + "\n").encode("ascii"))
        for p in points:
            f.write(PLY_VERTEX.pack(p["x"], p["y"], p["z"], *p["normal"], *p["rgb"],
                                    p["intensity"], p["return_number"],
                                    p["number_of_returns"], p["classification"],
                                    p["tree_id"], p["species"], p["sylva_class"],
                                    p["gps_time"]))


def expected(points):
    las_points, ply_points = [], []
    class_counts, return_counts = {}, {}
    for p in points:
        common = {k: p[k] for k in ("intensity", "return_number", "number_of_returns",
                                    "classification", "gps_time", "tree_id", "species",
                                    "sylva_class", "normal")}
        las_points.append(dict(
            x=p["x"], y=p["y"], z=p["z"], **common,
            user_data=p["user_data"], point_source_id=p["point_source_id"],
            scan_angle=p["scan_angle_raw"] * 0.006, scanner_channel=p["scanner_channel"],
            scan_direction=p["scan_direction"], edge_of_flight_line=p["edge_of_flight_line"],
            synthetic=p["class_flags"] & 1, key_point=(p["class_flags"] >> 1) & 1,
            withheld=(p["class_flags"] >> 2) & 1, overlap=(p["class_flags"] >> 3) & 1))
        ply_points.append(dict(x=f32(p["x"]), y=f32(p["y"]), z=f32(p["z"]), **common,
                               red=p["rgb"][0], green=p["rgb"][1], blue=p["rgb"][2]))
        c = str(p["classification"])
        class_counts[c] = class_counts.get(c, 0) + 1
        r = str(p["return_number"])
        return_counts[r] = return_counts.get(r, 0) + 1
    return {
        "las": {
            "version": "1.4", "point_format": 6, "record_length": RECORD_LENGTH,
            "count": len(points), "scale": list(LAS_SCALE), "offset": list(LAS_OFFSET),
            "min": [min(p[a] for p in points) for a in "xyz"],
            "max": [max(p[a] for p in points) for a in "xyz"],
            "extra_bytes_total_length": EXTRA.size,
            "extra_dims": [e[0] for e in EXTRA_BYTES],
            "classification_counts": class_counts, "return_counts": return_counts,
            "points": las_points,
        },
        "ply": {
            "count": len(points),
            "declared_properties": [n for _, n in PLY_PROPERTIES],
            "points": ply_points,
        },
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out_dir")
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=20240611)
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    points = make_points(args.count, args.seed)
    write_las(os.path.join(args.out_dir, "sample.las"), points)
    write_ply(os.path.join(args.out_dir, "sample.ply"), points)
    with open(os.path.join(args.out_dir, "expected.json"), "w") as f:
        json.dump(expected(points), f)
    print("wrote %d points to %s/{sample.las,sample.ply,expected.json}"
          % (len(points), args.out_dir))


if __name__ == "__main__":
    main()
