#!/usr/bin/python3
"""The training-data bundle read by independent readers: `sylva render scene.json -o x.tar`
of two cameras × two frames must be

- a tar that Python's tarfile reads, every member a regular file, names KEY.EXT with a
  six-digit KEY per view (frame-major, camera-minor) and the members of one KEY together,
  as WebDataset groups them;
- every member decodes: PNG (colour, masks) with Pillow at the frame's size, EXR with
  OpenImageIO's Python module with the channels asked for, JSON with json; the EXR's id
  channel equals the id mask; the metadata names the view;
- COCO: images[0].file_name is the view's colour member (KEY.png); every annotation's mask,
  its uncompressed RLE decoded here column-major (COCO's order, the first run of zeros), is
  exactly the pixels of its tree in the id channel, with its area, bbox and species; every
  tree seen in the id channel has one;
- the same bytes when rendered again.

Usage: check_bundle.py SYLVA OUT_DIR"""
import io
import json
import os
import re
import subprocess
import sys
import tarfile

from PIL import Image
import OpenImageIO as oiio
import numpy as np

from coco_rle import coco_mask


sylva, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


scene = {"seed": 3, "forest": {"trees": 6}, "image": {"width": 160, "height": 100},
         "cameras": [{}, {"position": [20, 8, -20], "target": [0, 6, 0]}],
         "quality": {"preset": "ground_truth"},
         "output": {"frames": 2, "fps": 6, "channels": ["colour", "Z", "id", "class", "species", "normal", "motion"],
                    "masks": ["id", "class", "species", "normal", "Z"], "coco": True}}
scene_path = os.path.join(out, "bundle.json")
with open(scene_path, "w") as f:
    json.dump(scene, f)
tar_path = os.path.join(out, "bundle.tar")
subprocess.run([sylva, "render", scene_path, "-o", tar_path], check=True, stdout=subprocess.DEVNULL)
with open(tar_path, "rb") as f:
    first = f.read()

with tarfile.open(tar_path) as tar:
    members = tar.getmembers()
    check(all(m.isfile() for m in members), "every member is a regular file")
    names = [m.name for m in members]
    pattern = re.compile(r"^(\d{6})\.([a-zA-Z.]+)$")
    keys = []
    for n in names:
        m = pattern.match(n)
        check(m is not None, "member name %s is KEY.EXT" % n)
        if m and (not keys or keys[-1] != m.group(1)):
            keys.append(m.group(1))
    check(keys == ["000000", "000001", "000002", "000003"], "one key a view, in order: %s" % keys)
    check(len(set(keys)) == len(keys), "each key's members are together")
    expected = ["png", "exr", "json", "Z.png", "id.png", "class.png", "species.png", "normal.png", "coco.json"]
    for key in keys:
        got = [n[len(key) + 1:] for n in names if n.startswith(key + ".")]
        check(sorted(got) == sorted(expected), "%s has %s" % (key, got))
        data = {e: tar.extractfile(key + "." + e).read() for e in got}
        colour = Image.open(io.BytesIO(data["png"]))
        colour.load()
        check(colour.size == (160, 100) and colour.mode == "RGB", "%s.png decodes, %s %s" % (key, colour.size, colour.mode))
        for mask in ["Z", "id", "class", "species", "normal"]:
            im = Image.open(io.BytesIO(data[mask + ".png"]))
            im.load()
            check(im.size == (160, 100), "%s.%s.png decodes (%s)" % (key, mask, im.mode))
        meta = json.loads(data["json"])
        check(meta["view"] == int(key) % 2 and meta["frame"] == int(key) // 2, "%s.json names its view and frame" % key)
        check(len(meta["trees"]) == 6 and all("box3d" in t and "dbh_m" in t for t in meta["trees"]), "%s.json has every tree" % key)
        coco = json.loads(data["coco.json"])
        check(len(coco["images"]) == 1 and "annotations" in coco, "%s.coco.json is COCO" % key)
        exr_path = os.path.join(out, key + ".exr")
        with open(exr_path, "wb") as f:
            f.write(data["exr"])
        inp = oiio.ImageInput.open(exr_path)
        check(inp is not None, "%s.exr opens" % key)
        spec = inp.spec()
        chans = list(spec.channelnames)
        want = {"R", "G", "B", "A", "Z", "id", "class", "species", "N.X", "N.Y", "N.Z", "motion.X", "motion.Y"}
        check(set(chans) == want, "%s.exr channels %s" % (key, chans))
        idc = chans.index("id")
        ids = np.frombuffer(inp.read_image(0, 0, idc, idc + 1, oiio.UINT32).tobytes(), dtype=np.uint32).reshape(100, 160)
        inp.close()
        mask = np.array(Image.open(io.BytesIO(data["id.png"]))).astype(np.uint32)
        check(np.array_equal(ids, mask), "%s.exr id equals %s.id.png" % (key, key))
        check(ids.max() >= 1, "%s shows trees" % key)
        file_name = coco["images"][0]["file_name"]
        check(file_name == key + ".png" and file_name in names and coco["images"][0]["width"] == 160 and coco["images"][0]["height"] == 100,
              "%s.coco.json: images[0].file_name %s is the view's colour member" % (key, file_name))
        seen = sorted(int(i) for i in np.unique(ids[ids > 0]))
        annotated = sorted(a["tree_id"] for a in coco["annotations"])
        check(annotated == seen, "%s.coco.json annotates the trees of the id channel %s (%s)" % (key, seen, annotated))
        species = {t["id"]: t["species_index"] for t in meta["trees"]}
        for a in coco["annotations"]:
            m = coco_mask(a["segmentation"])
            truth = ids == a["tree_id"]
            ok = m is not None and a["segmentation"]["size"] == [100, 160] and np.array_equal(m, truth)
            ys, xs = np.nonzero(truth)
            box = [int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1)] if len(xs) else None
            wrong = "" if ok else " (decoded: %s pixels, %d of them the tree's of %d)" % (
                "no mask" if m is None else int(m.sum()), 0 if m is None else int((m & truth).sum()), int(truth.sum()))
            check(ok and a["area"] == int(truth.sum()) and a["bbox"] == box and a["category_id"] == species[a["tree_id"]],
                  "%s.coco.json tree %d: the column-major RLE is its id pixels, area %d, bbox %s, category %d%s"
                  % (key, a["tree_id"], a["area"], a["bbox"], a["category_id"], wrong))

subprocess.run([sylva, "render", scene_path, "-o", tar_path], check=True, stdout=subprocess.DEVNULL)
with open(tar_path, "rb") as f:
    check(f.read() == first, "the same scene gives the same bytes")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
