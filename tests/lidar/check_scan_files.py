#!/usr/bin/env python3
"""A LiDAR scan written by the CLI as LAS and as PLY, decoded by readers we did not write;
its tar's GeoTIFF rasters read by Pillow; a batch job sweeping the flight's heading.

LAS 1.4 by copc.js (npm `copc`), PLY by three.js's PLYLoader (tests/lidar/reader/read_scan.mjs).
The two files come from one scan, so the two readers must find the same points: the same
count, coordinates (within a millimetre: LAS stores millimetres, PLY float32), intensity,
returns, classification, GPS time, tree id, species and Sylva class; the LAS must be version
1.4, point format 6, 49-byte records with the six extra-byte dimensions named.

Usage: check_scan_files.py SYLVA OUT_DIR
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = {
    "seed": 4, "forest": {"trees": 6, "density": 300}, "wind": {"strength": 0},
    "lidar": {"scanner": "drone", "altitude_m": 40, "speed_mps": 8, "pulse_rate_hz": 20000, "classification": "sylva"},
}


def main():
    sylva, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    scene = os.path.join(out, "scan.json")
    with open(scene, "w") as f:
        json.dump(SCENE, f)
    files = {}
    for ext in ("las", "ply"):
        files[ext] = os.path.join(out, "scan." + ext)
        subprocess.run([sylva, "render", scene, "-o", files[ext]], check=True, stdout=subprocess.DEVNULL)
    reader = os.path.join(HERE, "reader")
    if not os.path.isdir(os.path.join(reader, "node_modules")):
        print("the npm readers are not installed: run `npm ci --prefix tests/lidar/reader` (deploy/setup.sh does)")
        return 1
    decoded = json.loads(subprocess.run(["node", os.path.join(reader, "read_scan.mjs"), files["las"], files["ply"]], check=True,
                                        capture_output=True, text=True).stdout)
    las, ply = decoded["las"], decoded["ply"]
    fails = []

    def check(cond, what):
        if not cond:
            fails.append(what)

    check(las["version"] == "1.4" and las["point_format"] == 6 and las["record_length"] == 49, "LAS 1.4, format 6, 49 bytes a point")
    check(las["extra_dims"] == ["tree_id", "species", "sylva_class", "normal_x", "normal_y", "normal_z"], "extra bytes: %s" % las["extra_dims"])
    check(las["count"] == ply["count"] > 1000, "point counts: LAS %d, PLY %d" % (las["count"], ply["count"]))
    check(set(las["classification_counts"]) <= {"2", "64", "65", "66"} and "66" in las["classification_counts"],
          "Sylva's classes: %s" % las["classification_counts"])
    check(sum(las["header_counts_by_return"]) == las["count"], "counts by return add up to the point count")
    n = min(len(las["points"]), len(ply["points"]))
    bad = 0
    for a, b in zip(las["points"][:n], ply["points"][:n]):
        same = all(abs(a[k] - b[k]) <= 0.0011 for k in ("x", "y", "z"))
        for k in ("intensity", "return_number", "number_of_returns", "classification", "tree_id", "species", "sylva_class"):
            same = same and a[k] == b[k]
        same = same and abs(a["gps_time"] - b["gps_time"]) < 1e-9
        bad += not same
    check(n >= 1000 and bad == 0, "%d of %d points differ between the readers" % (bad, n))
    trees = {p["tree_id"] for p in las["points"]}
    check(len(trees) >= 3, "tree ids seen: %s" % sorted(trees))

    # The tar: its rasters read by Pillow (GeoTIFF tags, float pixels), its truth by json.
    import io
    import tarfile
    import numpy as np
    from PIL import Image
    tar_scene = dict(SCENE, output={"format": "tar"})
    with open(scene, "w") as f:
        json.dump(tar_scene, f)
    tar_file = os.path.join(out, "scan.tar")
    subprocess.run([sylva, "render", scene, "-o", tar_file], check=True, stdout=subprocess.DEVNULL)
    with tarfile.open(tar_file) as t:
        names = t.getnames()
        check(names == ["000000.las", "000000.json", "000000.chm.tif", "000000.dsm.tif", "000000.dtm.tif"], "tar members: %s" % names)
        truth = json.load(t.extractfile("000000.json"))
        rasters = {}
        for k in ("chm", "dsm", "dtm"):
            im = Image.open(io.BytesIO(t.extractfile("000000.%s.tif" % k).read()))
            tags = im.tag_v2
            check(tags.get(33550, (0,))[0] == 0.5 and 33922 in tags and 34735 in tags, "%s: GeoTIFF pixel scale, tie point, keys" % k)
            rasters[k] = np.array(im, dtype=np.float32)
    chm, dsm, dtm = rasters["chm"], rasters["dsm"], rasters["dtm"]
    check(np.allclose(chm, np.maximum(dsm - dtm, 0), atol=1e-4), "CHM = DSM - DTM")
    tallest = max(t["height_m"] for t in truth["trees"])
    check(abs(float(chm.max()) - tallest) < 1.0, "the CHM's top %.2f m against the tallest tree's %.2f m" % (chm.max(), tallest))
    print("tar: %s; CHM %dx%d up to %.2f m (tallest tree %.2f m)" % (names, chm.shape[1], chm.shape[0], chm.max(), tallest))

    # A batch job sweeping the flight's heading: each frame's sample is its scan's members.
    job = {"scene": SCENE, "sweeps": [{"field": "/lidar/heading_deg", "values": [0, 90]}], "shard_size": 10}
    job_file, job_dir = os.path.join(out, "job.json"), os.path.join(out, "job")
    with open(job_file, "w") as f:
        json.dump(job, f)
    subprocess.run(["rm", "-rf", job_dir], check=True)
    subprocess.run([sylva, "batch", job_file, "-o", job_dir], check=True, stdout=subprocess.DEVNULL)
    with tarfile.open(os.path.join(job_dir, "shard-000000.tar")) as t:
        members = t.getnames()
        las0, las1 = t.extractfile("00000000_000000.las").read(), t.extractfile("00000001_000000.las").read()
    want = ["%08d_000000.%s" % (k, m) for k in (0, 1) for m in ("las", "json", "chm.tif", "dsm.tif", "dtm.tif")]
    check(members == want, "the job's shard members: %s" % members)
    check(las0[:4] == b"LASF" and las1[:4] == b"LASF" and las0 != las1, "two flights, two scans")
    print("batch: %d members in the shard, headings 0 and 90 give %d and %d bytes of LAS" % (len(members), len(las0), len(las1)))
    print("LAS (%s): %d points, classes %s, returns %s; PLY (%s): %d points; %d points compared field by field" %
          (las["reader"], las["count"], las["classification_counts"], las["return_counts"], ply["reader"], ply["count"], n))
    for f in fails:
        print("FAIL:", f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
