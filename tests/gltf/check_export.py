#!/usr/bin/env python3
"""Whole-forest glTF export (`sylva export SCENE -o F.glb`) checked with tools we did not write.

Forests of 1, 100 and 10 000 trees are exported instanced (EXT_mesh_gpu_instancing) and flat
(a node per tree), still and animated (skins and wind channels, output.frames 3); one over its
output.gltf.max_mb must be refused. Then:
- the Khronos glTF validator (npm gltf-validator, tests/gltf/reader/validate.mjs): no errors
  in any file (warnings are printed);
- the files' JSON read here: tree nodes and their extras (a record per tree, the truth
  Sylva's ground-truth bundle gives for the same scene), the ground node, the bark and leaf
  materials, the camera (the scene's view, vertical field of view and aspect), the sun
  (KHR_lights_punctual, the scene's sun direction), skins and animations only when animated,
  the 10 000-tree instanced file a small multiple of the 1-tree file;
- three.js's GLTFLoader in headless Chromium (tests/gltf/viewer.html, Selenium and
  chromedriver, WebGL on SwiftShader): the 1- and 100-tree files seen through their own
  camera; the silhouette of their tree nodes against Sylva's own frame of the same scene
  (its class channel: trunk, branch, foliage), IoU >= 0.9;
- Blender's glTF importer in batch mode (tests/gltf/blender_import.py): the 1-tree flat files
  (still and animated) import, their objects carrying sylva_class "tree" and every tree's id.
Screenshots, masks and the comparison images are written to WORKDIR as PNG.

Usage: check_export.py SYLVA WORKDIR
Exit 0 passed, 1 failed, 77 skipped (node_modules, chromium, chromedriver, selenium or
blender missing; with SYLVA_REQUIRE_TOOLS=1 a missing tool fails instead). What can run
without the missing tool still runs and still fails the test when it finds a fault.
SYLVA_GLTF_FULL=1 adds the slow ones: the 100- and 10 000-tree animated files, the 10 000-tree
flat file and Blender's import of the 100-tree flat file (35 000 objects).
SYLVA_GLTF_VIEWER_QUERY appends to viewer.html's query (e.g. "&mipmaps=0").
"""
import base64
import concurrent.futures
import functools
import http.server
import importlib.util
import io
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tarfile
import tempfile
import threading
import time

import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
READER = os.path.join(HERE, "reader")
REQUIRE_TOOLS = os.environ.get("SYLVA_REQUIRE_TOOLS") == "1"
W, H = 480, 270
IOU_MIN = 0.9
# More of viewer.html's query (e.g. "&mipmaps=0", leaves sampled without mipmaps: a diagnosis).
VIEWER_QUERY = os.environ.get("SYLVA_GLTF_VIEWER_QUERY", "")
CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--no-first-run", "--disable-extensions",
                  "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=%d,%d" % (W + 40, H + 40))

BASE = {"seed": 3, "image": {"width": W, "height": H}, "ground": {"undergrowth": {"density": 0}}}
SCENES = {
    # One oak, framed: the camera 25 m off, looking at its middle. (Nearer, a leaf is more
    # texels on screen: leaves.frag raises a coarser mip level's alpha, which a viewer's
    # standard material does not, so far crowns are a little fuller in Sylva's frame.)
    "one": dict(BASE, forest={"trees": 1, "species": [{"name": "oak"}]},
                camera={"position": [-18, 11, 18], "target": [0, 11, 0], "fov_deg": 55}),
    # A stand of the default mix, seen from outside its south-west corner.
    "stand": dict(BASE, forest={"trees": 100}, camera={"position": [-85, 32, 85], "target": [0, 11, 0], "fov_deg": 36}),
    # 10 000 oaks at 600 stems/ha (8 representatives of the species); the default framing. One
    # species keeps the file (8 shared meshes) and the run short.
    "big": dict(BASE, forest={"trees": 10000, "density": 600, "species": [{"name": "oak"}]}),
}
WIND = {"strength": 3, "gustiness": 0.5}
STILL = {"strength": 0}


def scene_for(key, windy, frames=None):
    s = json.loads(json.dumps(SCENES[key]))
    s["wind"] = dict(WIND if windy else STILL)
    if frames:
        s["output"] = {"frames": frames, "fps": 12}
    return s


# name: (scene, flat, animated (output.gltf.animation), frames, how the CLI is given the scene).
# With frames the scene has a wind (WIND), else none. how: "block" (output.gltf in the file),
# "flag" (no block, --flat on the command line), "stdin" (the scene on standard input, -).
VARIANTS = {
    "one_inst": ("one", False, False, None, "stdin"),
    "one_flat": ("one", True, False, None, "flag"),
    "one_inst_anim": ("one", False, True, 3, "block"),
    "one_flat_anim": ("one", True, True, 3, "block"),
    "one_inst_frames_still": ("one", False, False, 3, "block"),  # frames 3 with animation false: the scene's time, still
    "stand_inst": ("stand", False, False, None, "block"),
    "big_inst": ("big", False, False, None, "block"),
}
# Over output.gltf.max_mb (1 MiB here): refused before the file is made, naming the estimate.
REFUSED = {"stand_inst_over_max_mb": ("stand", False, False, None, "block")}
# SYLVA_GLTF_FULL=1: the slow ones too (measured on 2 cores: the 100 and 10 000 animated files
# are 390 and 360 MB, 14 and 34 s to export, 30 s each to validate, 33 s in three.js).
if os.environ.get("SYLVA_GLTF_FULL") == "1":
    VARIANTS["stand_inst_anim"] = ("stand", False, True, 3, "block")
    VARIANTS["big_inst_anim"] = ("big", False, True, 3, "block")
    VARIANTS["big_flat"] = ("big", True, False, None, "block")
IN_BROWSER = [n for n in VARIANTS if n in ("one_inst", "one_flat", "one_inst_anim", "stand_inst", "stand_inst_anim")]
IN_BLENDER = ["one_flat", "one_flat_anim"]
if os.environ.get("SYLVA_GLTF_FULL") == "1":
    VARIANTS["stand_flat"] = ("stand", True, False, None, "block")  # the flat path: one_flat here, 600 trees in the unit tests
    IN_BLENDER.insert(0, "stand_flat")  # 35 139 objects: 25 s of import alone, 60 s beside the rest


class Checks:
    def __init__(self):
        self.fails = []
        self.missing = []

    def check(self, cond, what):
        print(("ok: " if cond else "FAIL: ") + what)
        if not cond:
            self.fails.append(what)
        return cond

    def tool_missing(self, what):
        print("SKIP: %s%s" % (what, " (SYLVA_REQUIRE_TOOLS=1: a failure)" if REQUIRE_TOOLS else ""))
        self.missing.append(what)


C = Checks()


# ---- the GLB's JSON ------------------------------------------------------------------------
def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != 0x46546C67 or version != 2 or length != len(data):
        raise ValueError("%s: not a GLB 2 file of its stated length (magic %08x, version %d, %d of %d bytes)" % (path, magic, version, length, len(data)))
    n, kind = struct.unpack_from("<I4s", data, 12)
    if kind != b"JSON":
        raise ValueError("%s: first chunk is %r, not JSON" % (path, kind))
    return json.loads(data[20:20 + n])


def local_matrix(node):
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major in the file
    t = np.array(node.get("translation", [0, 0, 0]), dtype=np.float64)
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    s = np.array(node.get("scale", [1, 1, 1]), dtype=np.float64)
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * s
    m[:3, 3] = t
    return m


def world_matrices(gltf):
    nodes = gltf.get("nodes", [])
    parent = {}
    for i, n in enumerate(nodes):
        for c in n.get("children", []):
            parent[c] = i
    cache = {}

    def world(i):
        if i not in cache:
            m = local_matrix(nodes[i])
            cache[i] = world(parent[i]) @ m if i in parent else m
        return cache[i]
    return [world(i) for i in range(len(nodes))]


def angle_deg(a, b):
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    c = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def tree_records(gltf):
    """Every tree's full extras record (one with height_m): a tree node's own extras, or an
    instanced node's extras.trees (one an instance). Nodes that only name their trees (a leaf
    clouds' instanced node's extras.tree_ids, a skinned mesh's extras.id) are references:
    each must name a tree that has a record, an instanced one an id an instance."""
    records, refs, tree_nodes, instanced_nodes, mismatched = [], [], 0, 0, []
    for n in gltf.get("nodes", []):
        ex = n.get("extras") or {}
        if ex.get("sylva_class") != "tree":
            continue
        tree_nodes += 1
        inst = (n.get("extensions") or {}).get("EXT_mesh_gpu_instancing")
        per_instance = None
        if isinstance(ex.get("trees"), list):
            records.extend(ex["trees"])
            per_instance = len(ex["trees"])
        elif isinstance(ex.get("tree_ids"), list):
            refs.extend(ex["tree_ids"])
            per_instance = len(ex["tree_ids"])
        elif "height_m" in ex:
            records.append(ex)
        elif "id" in ex:
            refs.append(ex["id"])
        else:
            mismatched.append("node %r: extras name no tree" % n.get("name"))
        if inst is not None:
            instanced_nodes += 1
            counts = {gltf["accessors"][a]["count"] for a in inst.get("attributes", {}).values()}
            if per_instance is None or counts != {per_instance}:
                mismatched.append("node %r: instance attributes of %s, %s per-instance trees" % (n.get("name"), sorted(counts), per_instance))
    known = {r.get("id") for r in records}
    stray = sorted({i for i in refs if i not in known})
    C.check(not mismatched and not stray, "tree nodes: every instance is a tree, every reference a tree with a record%s%s"
            % (": %s" % mismatched[:3] if mismatched else "", "; unknown ids %s" % stray[:5] if stray else ""))
    return records, tree_nodes, instanced_nodes


def check_structure(name, path, gltf, scene, flat, animated, truth):
    n_trees = scene["forest"]["trees"]
    used = gltf.get("extensionsUsed", [])
    records, tree_nodes, instanced_nodes = tree_records(gltf)
    ids = [r.get("id") for r in records]
    C.check(len(records) == n_trees and len(set(ids)) == n_trees,
            "%s: %d tree records with %d distinct ids for %d trees" % (name, len(records), len(set(ids)), n_trees))
    meshes = len(gltf.get("meshes", []))
    if flat:
        C.check("EXT_mesh_gpu_instancing" not in used and instanced_nodes == 0 and tree_nodes >= n_trees,
                "%s (flat): a node per tree (%d tree nodes, %d meshes), no EXT_mesh_gpu_instancing (extensionsUsed %s)" % (name, tree_nodes, meshes, used))
    elif not animated:
        C.check("EXT_mesh_gpu_instancing" in used and instanced_nodes > 0,
                "%s (instanced): EXT_mesh_gpu_instancing used, %d of %d tree nodes instanced, %d meshes" % (name, instanced_nodes, tree_nodes, meshes))
        if n_trees > 500:
            C.check(tree_nodes <= n_trees / 50, "%s: %d tree nodes for %d trees (a node per shared mesh)" % (name, tree_nodes, n_trees))
    else:
        print("  %s (instanced, animated): %d tree nodes, %d instanced, %d meshes, extensionsUsed %s; scene extras %s"
              % (name, tree_nodes, instanced_nodes, meshes, used, json.dumps((gltf.get("scenes") or [{}])[0].get("extras"))))
    keys = ("id", "species", "height_m", "dbh_m", "crown_width_m")
    lacking = [r for r in records if not all(k in r for k in keys)]
    C.check(not lacking, "%s: every tree record has %s%s" % (name, ", ".join(keys), " (first lacking: %s)" % json.dumps(lacking[0])[:300] if lacking else ""))
    if truth is not None:
        by_id = {t["id"]: t for t in truth["trees"]}
        worst, compared, wrong = 0.0, 0, []
        for r in records:
            t = by_id.get(r.get("id"))
            if t is None:
                continue
            compared += 1
            for k in ("height_m", "dbh_m", "crown_width_m"):
                try:
                    d = abs(float(r[k]) - float(t[k]))
                except (KeyError, TypeError, ValueError):
                    d = float("inf")
                worst = max(worst, d / max(1.0, abs(float(t.get(k, 1)))))
            if r.get("species") != t.get("species"):
                wrong.append((r.get("id"), r.get("species"), t.get("species")))
        C.check(compared == len(truth["trees"]) and worst < 1e-3 and not wrong,
                "%s: extras match the bundle's truth for %d of %d trees (height, dbh, crown width within %.2g relative; species%s)"
                % (name, compared, len(truth["trees"]), worst, " differ: %s" % wrong[:3] if wrong else " the same"))
    grounds = [n for n in gltf.get("nodes", []) if (n.get("extras") or {}).get("sylva_class") == "ground"]
    C.check(len(grounds) >= 1 and all("mesh" in n for n in grounds), "%s: %d ground node(s) with a mesh" % (name, len(grounds)))

    mats = gltf.get("materials", [])
    textured = lambda m: "baseColorTexture" in (m.get("pbrMetallicRoughness") or {})  # noqa: E731
    leaves = [m for m in mats if m.get("alphaMode") == "MASK"]
    bark = [m for m in mats if m.get("alphaMode", "OPAQUE") == "OPAQUE" and textured(m)]
    C.check(bool(leaves) and all(textured(m) and abs(m.get("alphaCutoff", 0.5) - 0.5) < 1e-6 and m.get("doubleSided") is True for m in leaves),
            "%s: leaf material(s) %s: MASK, alphaCutoff 0.5, doubleSided, baseColorTexture" % (name, [m.get("name") for m in leaves]))
    C.check(bool(bark), "%s: opaque textured material(s) (bark) %s" % (name, [m.get("name") for m in bark]))
    blended = [m.get("name") for m in mats if m.get("alphaMode") == "BLEND"]
    C.check(not blended, "%s: no BLEND material (%s)" % (name, blended))

    worlds = world_matrices(gltf)
    cams = gltf.get("cameras", [])
    cam_nodes = [i for i, n in enumerate(gltf.get("nodes", [])) if n.get("camera") == 0]
    if C.check(len(cams) >= 1 and len(cam_nodes) == 1, "%s: %d camera(s), the first on %d node(s)" % (name, len(cams), len(cam_nodes))):
        cam = cams[0]
        if cam.get("type") == "perspective":
            p = cam.get("perspective", {})
            fov = scene.get("camera", {}).get("fov_deg", 45)
            C.check(abs(p.get("yfov", 0) - math.radians(fov)) < 1e-5 and abs(p.get("aspectRatio", 0) - W / H) < 1e-4,
                    "%s: perspective yfov %.4f° (scene %.1f°), aspectRatio %.5f (image %.5f)"
                    % (name, math.degrees(p.get("yfov", 0)), fov, p.get("aspectRatio", 0), W / H))
        else:
            C.check(scene.get("camera", {}).get("projection") == "orthographic", "%s: camera type %s" % (name, cam.get("type")))
        m = worlds[cam_nodes[0]]
        if truth is not None:
            tc = truth["camera"]
            r = np.array(tc["opencv"]["R"], dtype=np.float64)
            pos = np.array(tc["position"], dtype=np.float64)
            dpos = float(np.linalg.norm(m[:3, 3] - pos))
            dfwd = angle_deg(-m[:3, 2], r[2])
            dup = angle_deg(m[:3, 1], -r[1])
            C.check(dpos < 0.01 and dfwd < 0.05 and dup < 0.05,
                    "%s: the camera node is Sylva's camera (position off by %.4f m, view direction %.4f°, up %.4f°)" % (name, dpos, dfwd, dup))
    lights = ((gltf.get("extensions") or {}).get("KHR_lights_punctual") or {}).get("lights", [])
    suns = [i for i, l in enumerate(lights) if l.get("type") == "directional"]
    sun_nodes = [i for i, n in enumerate(gltf.get("nodes", [])) if ((n.get("extensions") or {}).get("KHR_lights_punctual") or {}).get("light") in suns]
    if C.check("KHR_lights_punctual" in used and len(suns) == 1 and len(sun_nodes) == 1,
               "%s: KHR_lights_punctual with one directional light on one node (%d lights)" % (name, len(lights))) and truth is not None:
        d = angle_deg(-worlds[sun_nodes[0]][:3, 2], -np.array(truth["light"]["sun_direction"]))
        C.check(d < 0.5, "%s: the sun shines along the scene's sun direction (%.3f° off)" % (name, d))
    skins, anims = len(gltf.get("skins", [])), gltf.get("animations", [])
    channels = sum(len(a.get("channels", [])) for a in anims)
    if animated:
        C.check(skins > 0 and len(anims) > 0 and channels > 0, "%s (animated): %d skins, %d animations, %d channels" % (name, skins, len(anims), channels))
    else:
        C.check(skins == 0 and not anims, "%s (still): no skins (%d) and no animations (%d)" % (name, skins, len(anims)))
    return {"tree_nodes": tree_nodes, "meshes": len(gltf.get("meshes", [])), "skins": skins, "channels": channels}


# ---- Sylva's own frames --------------------------------------------------------------------
def sylva_frame(sylva, work, key, animated):
    """Sylva's frame of the scene (ground-truth preset): colour, the tree mask from the class
    channel (2 trunk, 3 branch, 4 foliage) and the bundle's metadata."""
    s = scene_for(key, animated)
    # Shadows and occlusion change the colour only (the class channel is the same without them).
    s["quality"] = {"preset": "ground_truth", "shadows": {"enabled": False}, "ambient_occlusion": False}
    s["output"] = {"format": "tar", "masks": ["class"]}
    tag = "%s_%s" % (key, "wind" if animated else "still")
    scene_path = os.path.join(work, "sylva_%s.json" % tag)
    with open(scene_path, "w") as f:
        json.dump(s, f)
    tar_path = os.path.join(work, "sylva_%s.tar" % tag)
    t0 = time.monotonic()
    subprocess.run([sylva, "render", scene_path, "-o", tar_path], check=True, stdout=subprocess.DEVNULL)
    took = time.monotonic() - t0
    with tarfile.open(tar_path) as t:
        colour = Image.open(io.BytesIO(t.extractfile("000000.png").read())).convert("RGB")
        cls = np.array(Image.open(io.BytesIO(t.extractfile("000000.class.png").read())))
        meta = json.load(t.extractfile("000000.json"))
    colour.save(os.path.join(work, "sylva_%s.png" % tag))
    mask = (cls >= 2) & (cls <= 4)
    Image.fromarray(mask.astype(np.uint8) * 255).save(os.path.join(work, "sylva_%s.mask.png" % tag))
    print("sylva render %s: %.2f s, %d tree pixels of %d" % (tag, took, mask.sum(), mask.size))
    return {"mask": mask, "meta": meta, "tag": tag}


# ---- tools ---------------------------------------------------------------------------------
def find(name):
    return shutil.which(name) or (("/usr/bin/" + name) if os.access("/usr/bin/" + name, os.X_OK) else None)


def start_validator(files, work):
    out = open(os.path.join(work, "validator.json"), "w+")
    err = open(os.path.join(work, "validator.log"), "w+")
    return subprocess.Popen(["node", os.path.join(READER, "validate.mjs"), "--json"] + files, stdout=out, stderr=err), out, err


def finish_validator(proc, out, err):
    rc = proc.wait()
    out.seek(0)
    err.seek(0)
    if rc not in (0, 1):
        C.check(False, "the validator ran (status %d): %s" % (rc, err.read().strip()[-2000:]))
        return {}
    return {os.path.basename(f["file"]): f for f in json.load(out)["files"]}


class Serve:
    """tests/gltf at /, WORKDIR at /work/, on 127.0.0.1 and a free port."""

    def __init__(self, work):
        root = HERE

        class Handler(http.server.SimpleHTTPRequestHandler):
            extensions_map = dict(http.server.SimpleHTTPRequestHandler.extensions_map,
                                  **{".js": "text/javascript", ".mjs": "text/javascript", ".glb": "model/gltf-binary", ".json": "application/json"})

            def translate_path(self, path):
                if path.startswith("/work/"):
                    return os.path.join(work, os.path.basename(path.split("?")[0]))
                return super().translate_path(path)

            def log_message(self, *args):
                pass

        self.httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Handler, directory=root))
        self.port = self.httpd.server_address[1]
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()

    def stop(self):
        self.httpd.shutdown()


def png_of(data_url):
    return Image.open(io.BytesIO(base64.b64decode(data_url.split(",", 1)[1]))).convert("RGB")


def browser_checks(work, names, frames, chromium, chromedriver):
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="sylva-gltf-chromium-")
    opts = Options()
    opts.binary_location = chromium
    for a in CHROMIUM_FLAGS + ("--user-data-dir=" + profile,):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    server = Serve(work)
    driver = None
    results = {}
    try:
        t0 = time.monotonic()
        driver = webdriver.Chrome(service=Service(executable_path=chromedriver), options=opts)
        driver.set_page_load_timeout(60)
        driver.set_script_timeout(120)
        print("chromium started in %.1f s" % (time.monotonic() - t0))
        def load(name, query):
            driver.get("http://127.0.0.1:%d/viewer.html?file=/work/%s.glb&w=%d&h=%d&t=0%s" % (server.port, name, W, H, query))
            state = None
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline:
                state = driver.execute_script("return window.sylvaResult ? window.sylvaResult.state : null")
                if state in ("done", "error"):
                    break
                time.sleep(0.1)
            return state, driver.execute_script("return window.sylvaResult || null") or {}

        diagnosed = False
        for name in names:
            key, _, animated, nframes, _ = VARIANTS[name]
            truth = frames[(key, nframes is not None)]
            t1 = time.monotonic()
            state, res = load(name, VIEWER_QUERY)
            took = time.monotonic() - t1
            for e in res.get("errors", []):
                print("  three.js error (%s): %s" % (name, e[:600]))
            for wmsg in res.get("warnings", [])[:10]:
                print("  three.js warning (%s): %s" % (name, wmsg[:600]))
            if not C.check(state == "done", "%s: three.js loaded and drew it (%s; %.1f s)" % (name, state, took)):
                results[name] = res
                continue
            st = res.get("stats", {})
            against = "Sylva's frame of the same scene"
            if animated and st.get("skinned_meshes", 0) == 0 and st.get("instanced_meshes", 0) > 0:
                # three.js 0.188 makes an InstancedMesh of an instanced skinned mesh, not skinned
                # (GLTFLoader: "@TODO: Can we support InstancedMesh + SkinnedMesh?"): it draws the
                # bind pose, which must be the rest pose, Sylva's still frame.
                truth = frames[(key, False)]
                against = "Sylva's still frame (three.js draws an instanced skinned mesh in its bind pose)"
            lit, sil = png_of(res["lit"]), png_of(res["silhouette"])
            lit.save(os.path.join(work, "%s.three.png" % name))
            sil.save(os.path.join(work, "%s.three_silhouette.png" % name))
            a = np.asarray(lit, dtype=np.float32)
            mine = np.asarray(sil.convert("L")) > 127
            theirs = truth["mask"]
            inter, union = int((mine & theirs).sum()), int((mine | theirs).sum())
            iou = inter / union if union else 0.0
            diff = np.zeros((H, W, 3), np.uint8)
            diff[mine & theirs] = (255, 255, 255)
            diff[mine & ~theirs] = (255, 64, 64)  # three.js only: red
            diff[~mine & theirs] = (64, 128, 255)  # Sylva only: blue
            Image.fromarray(diff).save(os.path.join(work, "%s.iou.png" % name))
            print("  %s: %s; load %.0f ms, draw %.0f ms; meshes %d (instanced %d with %d instances, skinned %d; tree %d, ground %d, other %d);"
                  " tree records %d; lights: %d directional; animations %s; camera %s"
                  % (name, res.get("gl_renderer"), res.get("load_ms", 0), res.get("render_ms", 0), st.get("meshes", 0), st.get("instanced_meshes", 0),
                     st.get("instances", 0), st.get("skinned_meshes", 0), st.get("tree_meshes", 0), st.get("ground_meshes", 0), st.get("other_meshes", 0),
                     st.get("tree_records", 0), st.get("directional_lights", 0), [(x["name"], round(x["duration"], 3), x["tracks"]) for x in res.get("animations", [])],
                     res.get("camera")))
            min_px = 800 if key == "one" else 8000
            C.check(float(a.std()) > 8 and len(np.unique(a.reshape(-1, 3)[::7], axis=0)) > 50,
                    "%s: the lit frame is not blank (std %.1f)" % (name, float(a.std())))
            C.check(mine.sum() >= min_px, "%s: %d tree pixels in three.js's silhouette (Sylva's frame: %d; at least %d)" % (name, mine.sum(), theirs.sum(), min_px))
            C.check(st.get("other_meshes", 0) == 0, "%s: every mesh is under a tree or ground node (%d others)" % (name, st.get("other_meshes", 0)))
            if VARIANTS[name][1] is False and not animated:
                C.check(st.get("instanced_meshes", 0) > 0 and st.get("instances", 0) >= SCENES[key]["forest"]["trees"],
                        "%s: three.js made InstancedMesh(es) for EXT_mesh_gpu_instancing (%d, %d instances)" % (name, st.get("instanced_meshes", 0), st.get("instances", 0)))
            if animated:
                C.check((st.get("skinned_meshes", 0) > 0 or VARIANTS[name][1] is False) and res.get("animations"),
                        "%s: three.js sees animations %s and %d skinned meshes (instanced ones are InstancedMesh in three.js, not skinned)"
                        % (name, [a["name"] for a in res.get("animations", [])], st.get("skinned_meshes", 0)))
            C.check(iou >= IOU_MIN, "%s: silhouette IoU against %s %.4f (>= %.2f; %d both, %d three.js only, %d Sylva only)"
                    % (name, against, iou, IOU_MIN, inter, int((mine & ~theirs).sum()), int((~mine & theirs).sum())))
            res["iou"] = iou
            results[name] = res
            if iou < IOU_MIN and not diagnosed and "mipmaps" not in VIEWER_QUERY:
                # The usual cause: the leaves' alpha averaged down the mip chain falls under the
                # cutoff, and far leaves vanish. The same file without mipmaps tells.
                diagnosed = True
                state2, res2 = load(name, VIEWER_QUERY + "&mipmaps=0")
                if state2 == "done":
                    sil2 = png_of(res2["silhouette"])
                    sil2.save(os.path.join(work, "%s.three_silhouette_no_mipmaps.png" % name))
                    m2 = np.asarray(sil2.convert("L")) > 127
                    print("  diagnosis: %s with its alpha-tested textures sampled without mipmaps: IoU %.4f (with them %.4f)"
                          % (name, (m2 & theirs).sum() / max(1, (m2 | theirs).sum()), iou))
    finally:
        if driver is not None:
            driver.quit()
        server.stop()
        shutil.rmtree(profile, ignore_errors=True)
    return results


def start_blender(blender, work, name):
    report = os.path.join(work, "%s.blender.json" % name)
    log = open(os.path.join(work, "%s.blender.log" % name), "w")
    cmd = [blender, "-b", "--factory-startup", "--python", os.path.join(HERE, "blender_import.py"), "--", os.path.join(work, name + ".glb"), report]
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    ended = {}
    started = time.monotonic()

    def wait():
        proc.wait()
        ended["t"] = time.monotonic()
    waiter = threading.Thread(target=wait, daemon=True)
    waiter.start()
    return proc, report, (started, ended, waiter), log


def finish_blender(name, proc, report, timing, log, expect_trees):
    started, ended, waiter = timing
    waiter.join(timeout=300)
    if waiter.is_alive():
        proc.kill()
        waiter.join()
    rc = proc.returncode
    took = ended["t"] - started
    log.close()
    try:
        with open(report) as f:
            rep = json.load(f)
    except (OSError, ValueError):
        rep = {"error": "no report (blender exit status %d): see %s" % (rc, log.name)}
    if "error" in rep:
        print("  blender (%s): %s" % (name, rep["error"][-1500:]))
    print("  blender %s: %.1f s (start + import; import %.1f s); objects %s; meshes %d; polygons %d; tree objects %d; materials %s; cameras %s; lights %s; armatures %d; actions %d%s"
          % (name, took, rep.get("import_s", 0), rep.get("objects_by_type"), rep.get("meshes", 0), rep.get("mesh_polygons", 0),
             rep.get("sylva_class_objects", {}).get("tree", 0), rep.get("material_blend"), rep.get("cameras"), rep.get("lights"),
             rep.get("armatures", 0), rep.get("actions", 0), "; numpy.bool shim on (numpy %s)" % rep.get("numpy") if rep.get("numpy_bool_shim") else ""))
    trees = rep.get("sylva_class_objects", {}).get("tree", 0)
    C.check(rc == 0 and "error" not in rep and rep.get("tree_ids", 0) == expect_trees and trees >= expect_trees and rep.get("meshes", 0) > 0,
            "%s: Blender %s's glTF importer %s imported it: %d objects with sylva_class tree naming %d distinct tree ids (of %d trees)"
            % (name, rep.get("blender"), rep.get("importer"), trees, rep.get("tree_ids", 0), expect_trees))
    return rep


# ---- the run -------------------------------------------------------------------------------
def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    sylva, work = sys.argv[1], os.path.abspath(sys.argv[2])
    os.makedirs(work, exist_ok=True)
    started = time.monotonic()
    helptext = subprocess.run([sylva, "export", "--help"], capture_output=True, text=True).stdout
    if not C.check("Positionals" in helptext and "--flat" in helptext,
                   "`sylva export --help` offers a SCENE positional and --flat (the whole-forest export)"):
        print(helptext)
        return 1

    # Exports, two at a time (2 cores; each spends seconds starting its device).
    sizes, times = {}, {}

    def export(name, variant):
        key, flat, animated, frames, how = variant
        s = scene_for(key, frames is not None, frames)
        if how == "block":
            s.setdefault("output", {})["gltf"] = {"flat": flat, "animation": animated}
        if name in REFUSED:
            s["output"]["gltf"]["max_mb"] = 1
        out = os.path.join(work, name + ".glb")
        scene_path = os.path.join(work, name + ".json")
        with open(scene_path, "w") as f:
            json.dump(s, f)
        cmd = [sylva, "export", "-" if how == "stdin" else scene_path, "-o", out] + (["--flat"] if how == "flag" else [])
        if os.path.exists(out):
            os.remove(out)
        t0 = time.monotonic()
        r = subprocess.run(cmd, input=json.dumps(s) if how == "stdin" else None, capture_output=True, text=True)
        return name, cmd, r, time.monotonic() - t0, out

    t_exports = time.monotonic()
    jobs = sorted(list(VARIANTS.items()) + list(REFUSED.items()), key=lambda kv: not kv[0].startswith("big"))  # the long ones first
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for name, cmd, r, took, out in pool.map(lambda kv: export(*kv), jobs):
            times[name] = took
            lines = " | ".join(r.stdout.strip().splitlines())
            what = "%s: `%s` (status %d, %.2f s)" % (name, " ".join(os.path.basename(c) for c in cmd), r.returncode, took)
            if name in REFUSED:
                C.check(r.returncode != 0 and not os.path.exists(out) and "max_mb" in r.stderr and "MiB" in r.stderr,
                        "%s refused, naming the estimate: %s" % (what, r.stderr.strip()[-400:]))
                continue
            if C.check(r.returncode == 0 and os.path.exists(out), "%s %s" % (what, (r.stderr.strip() or lines)[-800:])):
                sizes[name] = os.path.getsize(out)
                print("  %s: %d bytes; %s" % (name, sizes[name], lines))
    print("exports: %.1f s wall, %.1f s of exports" % (time.monotonic() - t_exports, sum(times.values())))
    done = [n for n in VARIANTS if n in sizes]

    # Blender runs beside the rest (it waits on its own process).
    blender = find("blender")
    blender_jobs = []
    if blender:
        for name in IN_BLENDER:
            if name in sizes:
                blender_jobs.append((name,) + start_blender(blender, work, name))
    else:
        C.tool_missing("blender (apt-get install blender: the flat files' import)")

    # The Khronos validator, beside Sylva's frames and three.js (one process, one core).
    have_node = find("node") and all(os.path.isdir(os.path.join(READER, "node_modules", p)) for p in ("gltf-validator", "three"))
    t_validator = time.monotonic()
    validator = start_validator([os.path.join(work, n + ".glb") for n in done], work) if have_node else None

    # Sylva's frames and the files' JSON.
    frames = {}
    for key, windy in {(VARIANTS[n][0], VARIANTS[n][3] is not None) for n in done if VARIANTS[n][0] != "big"}:
        frames[(key, windy)] = sylva_frame(sylva, work, key, windy)
    structure = {}
    for name in done:
        key, flat, animated, _, _ = VARIANTS[name]
        try:
            gltf = read_glb(os.path.join(work, name + ".glb"))
        except ValueError as e:
            C.check(False, str(e))
            continue
        windy = VARIANTS[name][3] is not None
        truth = frames[(key, windy)]["meta"] if (key, windy) in frames else None
        structure[name] = check_structure(name, os.path.join(work, name + ".glb"), gltf, scene_for(key, windy), flat, animated, truth)
    if "one_inst" in sizes and "big_inst" in sizes:
        ratio = sizes["big_inst"] / sizes["one_inst"]
        C.check(ratio < 100, "10 000 trees instanced are %.1f× the bytes of one tree (%d / %d; under 100×)" % (ratio, sizes["big_inst"], sizes["one_inst"]))
    if "big_flat" in sizes and "big_inst" in sizes:
        print("10 000 trees flat are %.1f× the instanced file" % (sizes["big_flat"] / sizes["big_inst"]))

    # three.js in Chromium.
    chromium, chromedriver = find("chromium") or find("chromium-browser"), find("chromedriver")
    have_selenium = importlib.util.find_spec("selenium") is not None
    if have_node and chromium and chromedriver and have_selenium:
        t0 = time.monotonic()
        results = browser_checks(work, [n for n in IN_BROWSER if n in sizes], frames, chromium, chromedriver)
        print("three.js in Chromium: %.1f s; IoU %s" % (time.monotonic() - t0, ", ".join("%s %.4f" % (n, r["iou"]) for n, r in results.items() if "iou" in r)))
    elif have_node:
        C.tool_missing("chromium, chromium-driver or python3-selenium (deploy/packages-build.txt)")

    if validator:
        reports = finish_validator(*validator)
        print("validator: %.1f s for %d files (beside the rest)" % (time.monotonic() - t_validator, len(done)))
        for name in done:
            rep = reports.get(name + ".glb")
            if rep is None:
                C.check(False, "%s: a validator report" % name)
                continue
            codes = "; ".join("%s %s ×%d: %s%s" % (c["severity"], c["code"], c["count"], c["message"], " (%s)" % c["pointer"] if c["pointer"] else "") for c in rep["codes"][:6])
            C.check(rep["numErrors"] == 0, "%s: glTF Validator %s: %d errors, %d warnings, %d infos%s"
                    % (name, rep["validator"], rep["numErrors"], rep["numWarnings"], rep["numInfos"], " — " + codes if codes else ""))
    else:
        C.tool_missing("node or tests/gltf/reader/node_modules (npm ci --prefix tests/gltf/reader; deploy/setup.sh does)")

    for job in blender_jobs:
        name = job[0]
        finish_blender(*job, expect_trees=SCENES[VARIANTS[name][0]]["forest"]["trees"])

    print("sizes: %s" % ", ".join("%s %.1f kB (%.2f s)" % (n, sizes[n] / 1e3, times[n]) for n in done))
    print("check_export: %.1f s in all; %d failures" % (time.monotonic() - started, len(C.fails)))
    for f in C.fails:
        print("FAIL:", f)
    if C.fails:
        return 1
    if C.missing:
        return 1 if REQUIRE_TOOLS else 77
    return 0


if __name__ == "__main__":
    sys.exit(main())
