#!/usr/bin/env python3
"""`sylva batch` end to end: sharding, resuming, the manifest and the shards' contents.

  check_batch.py SYLVA WORK

1. Sharding: the job rendered by one process, and by 4 parts (`--shards 4`): parts 0 to 2
   in parallel, started as a Kubernetes Indexed Job starts its pods (the part from
   JOB_COMPLETION_INDEX), leave no manifest while part 3 has not run; part 3 run alone
   (`--shard 3`) then completes the job, and the shards and the manifest equal the one
   process's byte for byte.
2. The shards are WebDataset tars: every member's name is FRAME_VIEW.EXT, every sample has
   its png, exr, json and coco.json, every frame shows trees (pixels of a tree in its EXR's
   id channel), the records' and the manifest's checksums (job, shards, frames) equal
   Python's xxhash (xxh3_128) of the bytes, every COCO mask, decoded column-major, is the
   pixels of its tree in the id channel and its image's file_name a member of the shard,
   frame k's scene in the manifest is the job's template with the sweeps' values of frame k.
3. Resume: a run killed in the middle of a shard, run again, keeps the complete shards
   (untouched: same inode and mtime), redoes the interrupted one, renders the rest; a
   complete shard damaged afterwards (one byte) is found and redone; the final manifest
   equals the uninterrupted run's.
4. A job with an invalid sweep is refused before anything is rendered (exit 2, the field
   named), and a folder holding another job's shards is refused.
"""
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import tarfile
import time

import numpy as np

from coco_rle import coco_mask
import OpenImageIO as oiio
from PIL import Image

try:
    import xxhash  # Debian's python3-xxhash (deploy/packages-build.txt): the checksums' independent implementation
except ImportError:
    print("FAIL the Python module xxhash is missing: apt-get install python3-xxhash (deploy/packages-build.txt)")
    sys.exit(1)

sylva, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failed = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failed.append(what)
    return ok


JOB = {
    "scene": {"forest": {"trees": 4, "area": {"width": 24, "depth": 24}}, "image": {"width": 128, "height": 72},
              "cameras": [{"position": [0, 6, 34], "target": [0, 5, 0]}], "output": {"coco": True}},
    "sweeps": [
        {"field": "/seed", "range": {"start": 7, "stop": 10}},
        {"field": "/light/sun_direction", "values": [[0.4, 1.0, 0.3], [-0.6, 0.5, 0.2]]},
        {"field": "/wind/strength", "values": [1, 8]},
    ],
    "frames": 10,
    "shard_size": 3,
}
job_path = os.path.join(work, "job.json")
with open(job_path, "w") as f:
    json.dump(JOB, f)
SHARDS = 4  # 10 frames in shards of 3


def batch(out, *args, env=None, check_rc=True):
    e = dict(os.environ)
    e.update(env or {})
    r = subprocess.run([sylva, "batch", job_path, "--out", out, *args], capture_output=True, text=True, env=e)
    if check_rc and r.returncode != 0:
        print(r.stdout, r.stderr)
        check(False, f"sylva batch {' '.join(args)} exits 0 (got {r.returncode})")
    return r


def read(path):
    """The file's bytes, b"" when there is none."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except FileNotFoundError:
        return b""


def xxh128(data):
    """As `xxh128sum` prints it: XXH3 128-bit, canonical (big-endian) hex."""
    return xxhash.xxh3_128_hexdigest(data)


def exr_ids(data, path):
    with open(path, "wb") as f:
        f.write(data)
    inp = oiio.ImageInput.open(path)
    spec = inp.spec()
    c = list(spec.channelnames).index("id")
    ids = np.frombuffer(inp.read_image(0, 0, c, c + 1, oiio.UINT32).tobytes(), dtype=np.uint32).reshape(spec.height, spec.width)
    inp.close()
    return ids


def start(out, *args, env=None):
    return subprocess.Popen([sylva, "batch", job_path, "--out", out, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env={**os.environ, **(env or {})})


# --- 1. one process against four parts -----------------------------------------------------
# The one process and parts 0 to 2 run at once (their folders apart; the CPUs are shared
# however they run), part 3 only once those are done.
one, four = os.path.join(work, "one"), os.path.join(work, "four")
t0 = time.time()
procs = [start(one)] + [start(four, "--shards", "4", env={"JOB_COMPLETION_INDEX": str(i)}) for i in range(3)]
outs = [p.communicate() for p in procs]
print(outs[0][0].strip())
for p, (o, e) in zip(procs, outs):
    if p.returncode != 0:
        print(o, e)
check(procs[0].returncode == 0 and "wrote" in outs[0][0] and os.path.exists(os.path.join(one, "manifest.json")), "one process writes the manifest")
check(all(p.returncode == 0 for p in procs[1:]), "parts 0, 1 and 2 of 4 exit 0")
for i, (o, e) in enumerate(outs[1:]):
    check(f"part {i} of 4" in o, f"part {i} took its index from JOB_COMPLETION_INDEX")
check(not os.path.exists(os.path.join(four, "manifest.json")) and not os.path.exists(os.path.join(four, "shard-000003.tar")),
      "with part 3 not run there is no manifest.json (and no shard 3)")
r = batch(four, "--shards", "4", "--shard", "3", env={"JOB_COMPLETION_INDEX": "0"})
print(r.stdout.strip())
print(f"one process and parts 0-2 at once, then part 3: {time.time() - t0:.1f} s")
check("part 3 of 4" in r.stdout and "wrote" in r.stdout, "part 3 (--shard 3 over JOB_COMPLETION_INDEX), run alone, completes the job and writes the manifest")
for s in range(SHARDS):
    name = f"shard-{s:06d}.tar"
    a, b = read(os.path.join(one, name)), read(os.path.join(four, name))
    check(a == b and len(a) > 0, f"{name}: the same {len(a)} bytes from one process and from part {s % 4} of 4 ({len(b)} bytes)")
m_one = open(os.path.join(one, "manifest.json"), "rb").read()
check(read(os.path.join(four, "manifest.json")) == m_one,
      "the manifest written by the last part (3) equals the one process's")

# --- 2. what the shards hold -----------------------------------------------------------------
manifest = json.loads(m_one)
check(manifest["frames"] == 10 and len(manifest["shards"]) == SHARDS and len(manifest["frame_index"]) == 10,
      "the manifest lists 10 frames in 4 shards")
job_text = json.dumps(json.load(open(os.path.join(one, "job.json"))), sort_keys=True, separators=(",", ":")).encode()
check(manifest["job_xxh128"] == xxh128(job_text), f"the manifest's job checksum is xxh128 of the job ({manifest['job_xxh128']})")
frame_sums = {f["frame"]: f["xxh128"] for f in manifest["frame_index"]}
for sh in manifest["shards"]:
    data = open(os.path.join(one, sh["file"]), "rb").read()
    record = json.load(open(os.path.join(one, sh["file"][:-len(".tar")] + ".json")))
    check(sh["bytes"] == len(data) == record["bytes"], f"{sh['file']}: its size is the manifest's and its record's")
    check(xxh128(data) == sh["xxh128"] == record["xxh128"] and record["job"] == manifest["job_xxh128"],
          f"{sh['file']}: xxh128 of its bytes {xxh128(data)} is the manifest's {sh['xxh128']} and its record's {record['xxh128']}")
    for f in record["frames"]:
        piece = data[f["offset"]:f["offset"] + f["bytes"]]
        check(len(piece) == f["bytes"] and xxh128(piece) == f["xxh128"] == frame_sums.get(f["frame"]),
              f"frame {f['frame']}: xxh128 of its bytes in {sh['file']} {xxh128(piece)} is its record's {f['xxh128']} and the manifest's {frame_sums.get(f['frame'])}")
    with tarfile.open(fileobj=io.BytesIO(data)) as t:
        names = t.getnames()
        samples = {}
        for n in names:
            key, ext = n.split(".", 1)
            samples.setdefault(key, set()).add(ext)
        expect = [f"{k:08d}_000000" for k in range(sh["first_frame"], sh["first_frame"] + sh["frames"])]
        check(sorted(samples) == expect, f"{sh['file']}: samples {expect[0]} … {expect[-1]}")
        check(all({"png", "exr", "json", "coco.json"} <= e for e in samples.values()), f"{sh['file']}: every sample has png, exr, json and coco.json")
        for key in samples:
            px = np.asarray(Image.open(io.BytesIO(t.extractfile(key + ".png").read())).convert("RGB"))
            ids = exr_ids(t.extractfile(key + ".exr").read(), os.path.join(work, "frame.exr"))
            trees = (ids > 0).mean()
            seen = np.unique(ids[ids > 0])
            if not check(px.shape == (72, 128, 3) and trees > 0.02 and len(seen) >= 2,
                         f"{key} shows trees: {100 * trees:.0f} % of its pixels are trees {seen.tolist()} in the EXR's id channel"):
                Image.fromarray(px).save(os.path.join(work, key + ".png"))
            # COCO: each mask, decoded column-major, is exactly its tree's pixels; every visible tree has one.
            coco = json.loads(t.extractfile(key + ".coco.json").read())
            file_name = coco["images"][0]["file_name"]
            check(len(coco["images"]) == 1 and file_name == key + ".png" and file_name in names,
                  f"{key}.coco.json: images[0].file_name {file_name} is the sample's colour member in the shard")
            anns = coco["annotations"]
            bad = [a["tree_id"] for a in anns if not (
                a["segmentation"]["size"] == [72, 128] and (m := coco_mask(a["segmentation"])) is not None
                and np.array_equal(m, ids == a["tree_id"]) and a["area"] == m.sum())]
            check(not bad and sorted(a["tree_id"] for a in anns) == seen.tolist(),
                  f"{key}.coco.json: the column-major RLE of trees {sorted(a['tree_id'] for a in anns)} is their id pixels"
                  + (f" (not for trees {bad})" if bad else ""))
for f in manifest["frame_index"]:
    k = f["frame"]
    seed, sun, wind = 7 + k // 4, JOB["sweeps"][1]["values"][(k // 2) % 2], JOB["sweeps"][2]["values"][k % 2]
    s = f["scene"]
    check(s["seed"] == seed and s["light"]["sun_direction"] == sun and s["wind"]["strength"] == wind and s["forest"]["trees"] == 4,
          f"frame {k}: seed {seed}, sun {sun}, wind {wind} (the last sweep fastest)")
    check(f["shard"] == k // 3, f"frame {k} is in shard {k // 3}")

# --- 3. resume ---------------------------------------------------------------------------------
res = os.path.join(work, "resume")
p = subprocess.Popen([sylva, "batch", job_path, "--out", res], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
part1 = os.path.join(res, "shard-000001.tar.part")
deadline = time.time() + 240
while time.time() < deadline and not (os.path.exists(part1) and os.path.getsize(part1) > 0):
    time.sleep(0.02)
p.send_signal(signal.SIGKILL)
p.wait()
check(os.path.exists(part1) and os.path.getsize(part1) > 0, "killed while shard 1 was half written")
kept = os.stat(os.path.join(res, "shard-000000.tar"))
r = batch(res)
print(r.stdout.strip())
check("redone" in r.stdout and " 1 redone, 1 kept" in r.stdout, "the rerun keeps shard 0, redoes shard 1, renders the rest")
again = os.stat(os.path.join(res, "shard-000000.tar"))
check((again.st_ino, again.st_mtime_ns) == (kept.st_ino, kept.st_mtime_ns), "shard 0 was not rewritten")
check(not os.path.exists(part1), "no .part is left")
check(open(os.path.join(res, "manifest.json"), "rb").read() == m_one, "the manifest after the resume equals the uninterrupted run's")
# A complete shard damaged on disk: found by its checksum and redone.
with open(os.path.join(res, "shard-000002.tar"), "r+b") as f:
    f.seek(700)
    b = f.read(1)
    f.seek(700)
    f.write(bytes([b[0] ^ 0x40]))
r = batch(res)
check("0 shards rendered, 1 redone, 3 kept" in r.stdout, f"a damaged shard is redone, the others kept ({r.stdout.strip().splitlines()[-2]})")
for s in range(SHARDS):
    name = f"shard-{s:06d}.tar"
    check(open(os.path.join(res, name), "rb").read() == open(os.path.join(one, name), "rb").read(), f"{name} after the resumes equals the uninterrupted run's")
check(open(os.path.join(res, "manifest.json"), "rb").read() == m_one, "the final manifest equals the uninterrupted run's")

# --- 4. refusals (the three at once) ------------------------------------------------------------
bad = dict(JOB, sweeps=[{"field": "/seed", "values": [1, 2]}, {"field": "/forest/trees", "values": [4, -3]}])
bad_path = os.path.join(work, "bad.json")
with open(bad_path, "w") as f:
    json.dump(bad, f)
other = dict(JOB, frames=9)
other_path = os.path.join(work, "other.json")
with open(other_path, "w") as f:
    json.dump(other, f)
refusals = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env) for cmd, env in [
    ([sylva, "batch", bad_path, "--out", os.path.join(work, "bad")], None),
    ([sylva, "batch", other_path, "--out", one], None),
    ([sylva, "batch", job_path, "--out", one, "--shards", "4"], {k: v for k, v in os.environ.items() if k != "JOB_COMPLETION_INDEX"})]]
(_, err_bad), (_, err_other), (_, err_index) = [p.communicate() for p in refusals]
check(refusals[0].returncode == 2 and "/sweeps/1/values/1" in err_bad and not os.path.exists(os.path.join(work, "bad")),
      f"an invalid sweep value is refused before any work, naming it: {err_bad.strip()}")
check(refusals[1].returncode == 1 and "another job" in err_other, f"a folder of another job's shards is refused: {err_other.strip()}")
check(refusals[2].returncode != 0 and "JOB_COMPLETION_INDEX" in err_index, "--shards without --shard or JOB_COMPLETION_INDEX is refused")

print("FAILED: " + "; ".join(failed) if failed else "batch: all checks passed")
sys.exit(1 if failed else 0)
