#!/usr/bin/env python3
"""Every picture in docs/images/ (but the benchmark plot) from one registry: its recipe, the
source folders it shows, and a record of what each file was made from (docs/images/sources.json).

  make.py                 make every picture (about 5 minutes on 2 cores with lavapipe)
  make.py NAME...         only these (grove.png or grove)
  make.py --list          the registry: each picture, what it shows, its recipe and sources
  make.py --check         fail when a picture is not what its recipe made from this checkout's
                          source trees (ctest docs_images_are_current)
  make.py --self-test     the check on temporary copies (ctest docs_images_self_test)

A picture is made into a work folder, checked (a PNG, not flat, milky or black: the self-test proves each refused), re-saved smaller
when it can be (optimize=True, an opaque alpha channel dropped) and moved into docs/images/;
then its entry in sources.json records the file's sha256, the git tree hash of each source
folder as it was in the working tree (tools/check/source_trees.py: a folder with uncommitted
changes recorded with "-modified", so the entry never matches a clean tree), the git blob hash
of each recipe file (scene files, the script) and the recipe's commands.

The check fails, one line per problem, when a file in docs/images/ has no recipe or no entry,
an entry's file is missing, a file's sha256 is not the recorded one (edited by hand), a source
folder's tree differs from the checkout's now (the picture shows other code) or a recipe file
changed. Making pictures is refused while renderer/, shaders/ or assets/ have uncommitted
changes, or when the sylva binary was built from other trees of them (tools/bench/publish.sh
refuses the same way for the benchmark). docs/pictures.md has the table.

The binaries: $SYLVA (default build/release/server/sylva), $SYLVA_BARKGEN (default
build/release/tools/barkgen/sylva-barkgen). Recipes that draw with PIL run /usr/bin/python3.
"""
import hashlib
import importlib.util
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "check"))
import source_trees  # noqa: E402 - the shared tree-hash code, found through the path above

IMAGES = os.path.join(ROOT, "docs", "images")
RECORD = "sources.json"
WHO = "pictures"
WHAT = "the pictures' source trees"
RENDERED = ["renderer", "shaders", "assets"]  # what every rendered picture shows; must be clean to make one
SKIPPED = {"benchmark-lavapipe.svg": "made by tools/bench/publish.sh with the benchmark reports it plots"}
SCENES = "tools/pictures/scenes"
PY = "/usr/bin/python3" if os.access("/usr/bin/python3", os.X_OK) else sys.executable


class Picture:
    """One file of docs/images/: what it shows, how it is made and from what.

    steps: argv lists run in order from the repository root; {out} is the file to write,
    {work} a scratch folder, {sylva} / {barkgen} the binaries, {python} a python3 with PIL.
    sources: folders whose git trees the picture depends on. files: the recipe's own files."""

    def __init__(self, name, shows, steps, files, sources=None, sylva=True):
        self.name, self.shows, self.steps, self.files = name, shows, steps, list(files)
        self.sources = list(sources if sources is not None else RENDERED)
        self.sylva = sylva  # whether the recipe runs the sylva binary (its trees are checked first)

    def commands(self):
        """The recipe as shell lines, as recorded (paths relative to the repository root)."""
        subst = {"{out}": f"docs/images/{self.name}", "{work}": "$WORK", "{sylva}": "build/release/server/sylva",
                 "{barkgen}": "build/release/tools/barkgen/sylva-barkgen", "{python}": PY}
        return [" ".join(w if w.startswith("$WORK") else shlex.quote(w) for w in substitute(step, subst)) for step in self.steps]


def substitute(step, subst):
    """A recipe step's words with the placeholders of `subst` replaced."""
    words = []
    for w in step:
        for k, v in subst.items():
            w = w.replace(k, v)
        words.append(w)
    return words


def render(scene, out):
    return ["{sylva}", "render", f"{SCENES}/{scene}", "-o", out]


FOLIAGE = ["impostor", "geometry", "billboard", "none"]
SEASONS = {"species.png": "summer", "species-autumn.png": "autumn", "species-winter.png": "winter"}
SEASON_SHOWS = {"summer": "every shipped species alone, side by side at one scale under the same light",
                "autumn": "the same species in autumn colours", "winter": "the same species in winter, the broadleaves leaf-off"}

PICTURES = [
    Picture("grove.png", "120 trees on a quarter hectare (500 stems/ha): beeches, spruces of 60–90 years, birches of "
            "14–18 m, clustered, suppressed trees under the canopy; 960×540, 4× MSAA (the README's opening picture)",
            [render("grove.json", "{out}")], [f"{SCENES}/grove.json"]),
    Picture("foliage-modes.png", "foliage modes impostor, geometry, billboard, none side by side: an oak and two birches, "
            "320×240 each (the scenes of the foliage goldens)",
            [render(f"foliage-{m}.json", "{work}/" + m + ".png") for m in FOLIAGE]
            + [["{python}", "tools/pictures/side_by_side.py", "{out}", "6"] + ["{work}/" + m + ".png" for m in FOLIAGE]],
            [f"{SCENES}/foliage-{m}.json" for m in FOLIAGE] + ["tools/pictures/side_by_side.py"]),
    Picture("light-before-after.png", "the grove of 40 oaks, birches and spruces lit as if the trees were not there "
            "(quality.shadows.enabled false, ambient_occlusion false) and by default; 640×360, 4× MSAA",
            [render("light-before.json", "{work}/before.png"), render("light-after.json", "{work}/after.png"),
             ["{python}", "tools/pictures/side_by_side.py", "{out}", "8", "{work}/before.png", "{work}/after.png"]],
            [f"{SCENES}/light-before.json", f"{SCENES}/light-after.json", "tools/pictures/side_by_side.py"]),
    Picture("bark-atlas-furrowed.png", "the Wang tiles synthesized from the furrowed bark exemplar: plain, hollow and "
            "crotch rows (sylva-barkgen --atlas)",
            [["{barkgen}", "--atlas", "furrowed", "{out}"]], [], sources=["renderer", "tools/barkgen"], sylva=False),
    Picture("bark-closeup.png", "bark on an oak's first fork close up (the tree of the bark-seam test, seed 2), "
            "tessellated to level 4, no leaves; 640×480",
            [render("bark-closeup.json", "{out}")], [f"{SCENES}/bark-closeup.json"]),
    Picture("playground.png", "the playground page (GET /) after its first render, headless Chromium at 1400×1000",
            [["{python}", "tools/pictures/playground_picture.py", "{out}"]], ["tools/pictures/playground_picture.py", "tests/e2e/browser_session.py"],
            sources=RENDERED + ["server/http/playground"]),
] + [
    Picture(name, SEASON_SHOWS[season] + " (seed 3, 62 m away, 240×400 each)", [["tools/gallery.sh", "{out}", season]],
            ["tools/gallery.sh"])
    for name, season in SEASONS.items()
] + [
    Picture("forest-scale.png", "100 000 trees from 120 m; a 1200-tree stand with tree-level detail and with every "
            "tree by its elements", [["tools/forest_scale_picture.sh", "{out}"]], ["tools/forest_scale_picture.sh"]),
    Picture("land.png", "a valley at dawn from the shipped height map, a forested slope at noon, a winter stand on "
            "rolling land, 100 000 trees on rolling land from 120 m", [["tools/land_picture.sh", "{out}"]],
            ["tools/land_picture.sh"]),
    Picture("sky.png", "the grove under the physical sky, at sunset by date and place, overcast; 100 000 trees in "
            "clear air and at 5 km visibility", [["tools/sky_picture.sh", "{out}"]], ["tools/sky_picture.sh"]),
    Picture("training-data.png", "colour, semantic class, tree id, camera-space normal and motion of one view (a "
            "ground-truth tar bundle)", [["tools/training_data_picture.sh", "{out}"]], ["tools/training_data_picture.sh"]),
    Picture("lidar.png", "an airborne scan of 1 ha with 500 trees: the point cloud by tree id and its canopy height "
            "model", [["tools/lidar/picture.sh", "{out}"]],
            ["tools/lidar/picture.sh", "tools/lidar/picture.py", "docs/lidar-stand.json"]),
    Picture("gltf.png", "Sylva's frame of a 100-tree stand, three.js drawing its exported .glb, the two silhouettes "
            "(the work folder of the glTF export check)",
            [["{python}", "tests/gltf/check_export.py", "{sylva}", "{work}/gltf"],
             ["{python}", "tools/gltf/picture.py", "{work}/gltf", "{out}"]],
            ["tools/gltf/picture.py"], sources=RENDERED + ["tests/gltf"]),
]
BY_NAME = {p.name: p for p in PICTURES}


# --- hashes -------------------------------------------------------------------------------------

def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def blob_hash(path):
    """The git blob hash of a file's bytes as they are now (None when it does not exist)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        return None
    return hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()


def checkout_files(root, files):
    return {f: blob_hash(os.path.join(root, f)) for f in files}


# --- the check ----------------------------------------------------------------------------------

def load_record(images):
    path = os.path.join(images, RECORD)
    if not os.path.exists(path):
        return {}
    with open(path, encoding="utf-8") as f:
        return json.load(f).get("images", {})


def problems(images, record, pictures, here_trees, here_files):
    """Why the files in `images` are not what `pictures` make from the trees `here_trees` and
    the recipe files `here_files` (empty: every picture is current)."""
    out = []
    remake = lambda n: f"run tools/pictures/make.py {n}"  # noqa: E731
    by_name = {p.name: p for p in pictures}
    on_disk = sorted(n for n in os.listdir(images) if os.path.isfile(os.path.join(images, n)) and n != RECORD)
    for n in on_disk:
        if n in SKIPPED:
            continue
        if n not in by_name:
            out.append(f"docs/images/{n} has no recipe in tools/pictures/make.py: add one to PICTURES (or remove the file)")
        elif n not in record:
            out.append(f"docs/images/{n} has no entry in docs/images/{RECORD} (not made by make.py): {remake(n)}")
    for n in sorted(record):
        if n not in by_name and n not in on_disk:
            out.append(f"docs/images/{RECORD} names {n}, which neither exists nor has a recipe: "
                       "any run of tools/pictures/make.py drops the entry")
    for p in pictures:
        n = p.name
        path = os.path.join(images, n)
        if not os.path.isfile(path):
            out.append(f"docs/images/{n} is missing: {remake(n)}")
            continue
        entry = record.get(n)
        if entry is None:
            continue
        if sha256(path) != entry.get("sha256"):
            out.append(f"docs/images/{n} is not the file make.py made (its sha256 differs from the recorded one: "
                       f"changed by hand?): {remake(n)}")
        theirs = entry.get("sources", {})
        for d in p.sources:
            mine, rec = here_trees[d], theirs.get(d)
            if rec == mine:
                continue
            if rec is None:
                why = f"without recording {d}/"
            elif str(rec).endswith(source_trees.MODIFIED):
                out.append(f"docs/images/{n} was made from {d}/ with uncommitted changes (recorded {rec[:12]}"
                           f"{source_trees.MODIFIED}, the checkout's is {mine[:12]}): make it again from committed "
                           f"files; {remake(n)}")
                continue
            else:
                why = f"from {d}/ tree {rec[:12]}"
            out.append(f"docs/images/{n} was made {why}, the checkout's {d}/ is {mine[:12]}: "
                       f"the code it shows changed; {remake(n)}")
        rec_files = entry.get("recipe", {}).get("files", {})
        for f in p.files:
            if rec_files.get(f) != here_files[f]:
                why = ("is not in its entry" if f not in rec_files else
                       "is missing" if here_files[f] is None else "changed since the picture was made")
                out.append(f"docs/images/{n}: its recipe file {f} {why}: {remake(n)}")
    return out


def check():
    folders = sorted({d for p in PICTURES for d in p.sources})
    here = source_trees.checkout_trees(ROOT, folders, WHO, WHAT)
    files = checkout_files(ROOT, sorted({f for p in PICTURES for f in p.files}))
    failed = problems(IMAGES, load_record(IMAGES), PICTURES, here, files)
    for f in failed:
        print("FAIL:", f)
    skipped = "; ".join(f"{n} skipped ({why})" for n, why in SKIPPED.items())
    trees = ", ".join(f"{d}/ {here[d][:12]}" for d in folders)
    print(f"pictures: {'ok' if not failed else 'stale'}: {len(PICTURES)} pictures against {trees}; {skipped}")
    return 1 if failed else 0


# --- the self-test ------------------------------------------------------------------------------

def self_test():
    """The check fails on a stale tree, a modified tree, an unrecorded source, a missing entry, a
    changed file, a missing file, a file without a recipe and a changed recipe file, and passes on
    current ones; recorded_trees marks a folder with uncommitted changes. All on temporary copies."""
    folders = RENDERED + ["server/http/playground"]
    here = source_trees.checkout_trees(ROOT, folders, WHO, WHAT)
    bad, cases = 0, 0

    def expect(what, failed, should_fail):
        nonlocal bad, cases
        cases += 1
        if bool(failed) != should_fail:
            print(f"FAIL: self-test: {what}: {'stale' if failed else 'current'}, expected the other"
                  + (f" ({failed})" if failed else ""))
            bad += 1

    with tempfile.TemporaryDirectory() as tmp:
        images, recipe = os.path.join(tmp, "images"), os.path.join(tmp, "scene.json")
        os.makedirs(images)
        for n, data in (("a.png", b"\x89PNG a"), ("b.png", b"\x89PNG b"), ("benchmark-lavapipe.svg", b"<svg/>")):
            with open(os.path.join(images, n), "wb") as f:
                f.write(data)
        with open(recipe, "w") as f:
            f.write('{"seed": 1}\n')
        pictures = [Picture("a.png", "a", [], [recipe]), Picture("b.png", "b", [], [], sources=folders)]
        files = checkout_files(tmp, [recipe])

        def record():
            return {p.name: {"sha256": sha256(os.path.join(images, p.name)), "sources": {d: here[d] for d in p.sources},
                             "recipe": {"name": p.name, "files": {f: files[f] for f in p.files}}} for p in pictures}

        def run(rec, trees=None, fs=None):
            return problems(images, rec, pictures, trees or here, fs or files)

        expect("current entries", run(record()), False)
        expect("another renderer tree", run(record(), dict(here, renderer="0" * 40)), True)
        r = record()
        r["b.png"]["sources"]["shaders"] = here["shaders"] + source_trees.MODIFIED
        expect("a shaders tree recorded with uncommitted changes", run(r), True)
        r = record()
        del r["b.png"]["sources"]["server/http/playground"]
        expect("a source folder not recorded", run(r), True)
        r = record()
        del r["a.png"]
        expect("a picture without an entry", run(r), True)
        expect("a changed recipe file", run(record(), fs={recipe: "1" * 40}), True)
        r = record()
        with open(os.path.join(images, "a.png"), "r+b") as f:
            f.seek(2)
            f.write(b"X")
        expect("a file changed after it was made", run(r), True)
        expect("entries made again", run(record()), False)
        r = record()
        os.rename(os.path.join(images, "b.png"), os.path.join(tmp, "b.png"))
        expect("an entry whose file is missing", run(r), True)
        os.rename(os.path.join(tmp, "b.png"), os.path.join(images, "b.png"))
        with open(os.path.join(images, "c.png"), "wb") as f:
            f.write(b"c")
        expect("a file without a recipe", run(record()), True)
        os.remove(os.path.join(images, "c.png"))
        expect("current again", run(record()), False)

        # A folder with uncommitted changes is recorded so that it never matches, not even the
        # same files committed; the folder is refused as dirty (a scratch repository).
        repo = os.path.join(tmp, "repo")
        os.makedirs(os.path.join(repo, "renderer"))

        def g(*args):
            config = ["-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false"]
            subprocess.run(["git", "-C", repo, *config, *args], capture_output=True, text=True, check=True)

        g("init", "-q")
        with open(os.path.join(repo, "renderer", "x.cpp"), "w") as f:
            f.write("int x;\n")
        g("add", "-A")
        g("commit", "-q", "-m", "x")
        clean = source_trees.recorded_trees(repo, ["renderer"], WHO, WHAT)
        cases += 1
        if source_trees.dirty(repo, ["renderer"], WHO) or clean["renderer"].endswith(source_trees.MODIFIED):
            print("FAIL: self-test: a clean folder is taken for one with uncommitted changes")
            bad += 1
        with open(os.path.join(repo, "renderer", "x.cpp"), "w") as f:
            f.write("int y;\n")
        made = source_trees.recorded_trees(repo, ["renderer"], WHO, WHAT)
        cases += 1
        if not made["renderer"].endswith(source_trees.MODIFIED) or source_trees.dirty(repo, ["renderer"], WHO) != ["renderer"]:
            print(f"FAIL: self-test: a folder with uncommitted changes is recorded as {made['renderer']}")
            bad += 1
        g("commit", "-q", "-a", "-m", "y")
        now = source_trees.checkout_trees(repo, ["renderer"], WHO, WHAT)
        alone = os.path.join(tmp, "alone")
        os.makedirs(alone)
        shutil.copyfile(os.path.join(images, "a.png"), os.path.join(alone, "a.png"))
        p = [Picture("a.png", "a", [], [], sources=["renderer"])]
        entry = lambda trees: {"a.png": {"sha256": sha256(os.path.join(alone, "a.png")), "sources": trees}}  # noqa: E731
        expect("a picture made from the same files committed", problems(alone, entry(now), p, now, {}), False)
        expect("a picture made from uncommitted changes, the same files since committed",
               problems(alone, entry(made), p, now, {}), True)
    # The make-time check refuses a flat, milky or black picture and takes a real one.
    try:
        from PIL import Image
    except ImportError:
        Image = None
    if Image is None:
        print("FAIL: self-test: no PIL for the picture cases (apt-get install python3-pil)")
        bad += 1
    else:
        import random
        rng = random.Random(1)
        noise = lambda lo, hi: Image.frombytes("RGB", (64, 64), bytes(rng.randint(lo, hi) for _ in range(64 * 64 * 3)))  # noqa: E731
        for what, im, refused in (("a flat grey picture", Image.new("RGB", (64, 64), (128, 128, 128)), True),
                                  ("a milky picture", noise(215, 235), True),
                                  ("a black picture", noise(0, 16), True),
                                  ("grove.png", Image.open(os.path.join(IMAGES, "grove.png")).convert("RGB"), False)):
            cases += 1
            if bool(unfit(im)) != refused:
                print(f"FAIL: self-test: {what} is {'refused' if unfit(im) else 'taken'}, expected the other")
                bad += 1
    print(f"pictures: self-test {'passed' if not bad else 'FAILED'} ({cases} cases)")
    return 1 if bad else 0


# --- making pictures ----------------------------------------------------------------------------

def binary_trees(path):
    """The renderer/shaders/assets trees a sylva binary was built from (cmake/SylvaRevision.cmake
    puts them in it as text), or None where it does not say."""
    with open(path, "rb") as f:
        m = re.search(rb"renderer=([0-9a-f]{40}(?:-modified)?) shaders=([0-9a-f]{40}(?:-modified)?) "
                      rb"assets=([0-9a-f]{40}(?:-modified)?)", f.read())
    return dict(zip(RENDERED, (g.decode() for g in m.groups()))) if m else None


def snapshot(path, into, probe, answers):
    """A copy of a binary to run for the whole run, so that a rebuild meanwhile cannot break a
    recipe half way (a copy taken while the linker writes it fails to start: tried again).
    probe: arguments that make it answer at once, with an exit status in answers."""
    copy = os.path.join(into, os.path.basename(path))
    for _ in range(20):
        try:
            shutil.copyfile(path, copy)
            os.chmod(copy, 0o755)
            if subprocess.run([copy, *probe], capture_output=True, timeout=60).returncode in answers:
                return copy
        except (OSError, subprocess.TimeoutExpired):
            pass
        time.sleep(3)
    refuse(f"{path} does not run (being rebuilt?); try again")


def refuse(msg):
    print(f"make: {msg}", file=sys.stderr)
    sys.exit(1)


# Every picture of docs/images/ has a channel spread of 33 or more and a mean well above black.
MIN_SPREAD = 12.0  # below it a picture is one flat colour or milky (fog, an unlit or washed-out frame)
MIN_MEAN = 12.0  # below it a picture is black


def unfit(rgb):
    """Why an RGB picture must not be published (None: it may): flat, milky or black."""
    from PIL import ImageStat

    stat = ImageStat.Stat(rgb)
    spread, mean = max(stat.stddev), sum(stat.mean) / 3
    if spread < MIN_SPREAD:
        return f"flat or milky: the channels' standard deviation is at most {spread:.1f} (under {MIN_SPREAD:.0f})"
    if mean < MIN_MEAN:
        return f"black: the mean level is {mean:.1f} of 255 (under {MIN_MEAN:.0f})"
    return None


def settle(path):
    """Checks the picture (a PNG, not flat, milky or black) and re-saves it smaller where it can."""
    from PIL import Image

    with Image.open(path) as im:
        im.load()
    if im.format != "PNG":
        raise RuntimeError(f"not a PNG ({im.format})")
    rgb = im.convert("RGB")
    refused = unfit(rgb)
    if refused:
        raise RuntimeError(refused)
    if im.mode == "RGBA" and im.getchannel("A").getextrema() == (255, 255):
        im = rgb  # opaque: the alpha channel says nothing
    elif im.mode not in ("RGB", "RGBA", "L", "P"):
        im = rgb
    smaller = path + ".opt.png"
    im.save(smaller, optimize=True)
    if os.path.getsize(smaller) < os.path.getsize(path) or im is rgb:
        os.replace(smaller, path)
    else:
        os.remove(smaller)
    return im.size


def write_record(entries):
    path = os.path.join(IMAGES, RECORD)
    doc = {"about": "What each picture of docs/images/ was made from: made by tools/pictures/make.py, checked by "
                    "`tools/pictures/make.py --check` (ctest docs_images_are_current); do not edit.",
           "images": {k: entries[k] for k in sorted(entries)}}
    text = json.dumps(doc, indent=2, ensure_ascii=False)
    text = re.sub(r"\[\s+(\d+),\s+(\d+)\s+\]", r"[\1, \2]", text)  # a picture's size on one line
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        f.write(text + "\n")
    os.replace(path + ".tmp", path)


def make_one(p, binaries):
    """Runs p's recipe into a work folder and moves the picture into docs/images/; its entry."""
    before = source_trees.recorded_trees(ROOT, p.sources, WHO, WHAT)
    files = checkout_files(ROOT, p.files)
    with tempfile.TemporaryDirectory(prefix="sylva-picture-") as work:
        out = os.path.join(work, "out-" + p.name)
        subst = {"{out}": out, "{work}": work, "{python}": PY, **binaries}
        env = dict(os.environ, SYLVA=binaries["{sylva}"], SYLVA_BARKGEN=binaries["{barkgen}"])
        for step in p.steps:
            argv = substitute(step, subst)
            r = subprocess.run(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if r.returncode != 0:
                tail = "\n".join(r.stdout.rstrip().splitlines()[-25:])
                raise RuntimeError(f"{shlex.join(argv)} exited {r.returncode}:\n{tail}")
        if not os.path.isfile(out):
            raise RuntimeError(f"the recipe wrote no {out}")
        size = settle(out)
        shutil.move(out, os.path.join(IMAGES, p.name))
    after = source_trees.recorded_trees(ROOT, p.sources, WHO, WHAT)
    # A folder that changed while the picture was made is recorded as modified: it cannot match.
    trees = {d: before[d] if before[d] == after[d] else before[d].removesuffix(source_trees.MODIFIED) + source_trees.MODIFIED
             for d in p.sources}
    if checkout_files(ROOT, p.files) != files:
        files = {f: None for f in files}
    return {"sha256": sha256(os.path.join(IMAGES, p.name)), "sources": trees,
            "recipe": {"name": p.name.removesuffix(".png"), "commands": p.commands(), "files": files},
            "size": list(size), "bytes": os.path.getsize(os.path.join(IMAGES, p.name))}


def make(names):
    if os.path.realpath(sys.executable) != os.path.realpath(PY):
        # Another python3 started make.py (a pyenv shim puts its folder first in PATH): the
        # recipes' tools get PATH without it, or Blender's embedded Python (the glTF check) takes
        # that Python's home, without numpy.
        own = os.path.realpath(os.path.dirname(sys.executable))
        os.environ["PATH"] = os.pathsep.join(d for d in os.environ.get("PATH", "").split(os.pathsep)
                                             if os.path.realpath(d) != own)
    if importlib.util.find_spec("PIL") is None:  # settle() needs it
        if os.path.realpath(sys.executable) != os.path.realpath(PY):
            os.execv(PY, [PY, os.path.abspath(__file__), *names])
        refuse("PIL is needed to check and save the pictures (apt-get install python3-pil)")
    chosen = PICTURES
    if names:
        unknown = [n for n in names if n not in BY_NAME and n + ".png" not in BY_NAME]
        if unknown:
            refuse(f"no picture named {', '.join(unknown)} (make.py --list)")
        chosen = [BY_NAME[n] if n in BY_NAME else BY_NAME[n + ".png"] for n in names]
    here = source_trees.checkout_trees(ROOT, RENDERED, WHO, WHAT)
    changed = source_trees.dirty(ROOT, RENDERED, WHO, here, WHAT)
    if changed:
        subprocess.run(["git", "-C", ROOT, "status", "--short", "--", *changed], stdout=sys.stderr)
        refuse(f"{', '.join(d + '/' for d in changed)} {'has' if len(changed) == 1 else 'have'} uncommitted changes; "
               "commit them first (the pictures must name clean trees)")
    with tempfile.TemporaryDirectory(prefix="sylva-pictures-bin-") as bin_dir:
        return make_all(chosen, here, bin_dir)


def make_all(chosen, here, bin_dir):
    sylva = os.path.abspath(os.environ.get("SYLVA") or os.path.join(ROOT, "build/release/server/sylva"))
    barkgen = os.path.abspath(os.environ.get("SYLVA_BARKGEN") or os.path.join(ROOT, "build/release/tools/barkgen/sylva-barkgen"))
    binaries = {"{sylva}": sylva, "{barkgen}": barkgen}
    if any(p.sylva for p in chosen):
        if not os.access(sylva, os.X_OK):
            refuse(f"no sylva binary at {sylva}: build it (cmake --build --preset release) or set $SYLVA")
        binaries["{sylva}"] = snapshot(sylva, bin_dir, ["--help"], {0})
        built = binary_trees(binaries["{sylva}"])
        if built is None:
            print(f"make: warning: {sylva} does not say which trees it was built from", file=sys.stderr)
        elif built != here:
            refuse(f"{sylva} was built from {built}, the checkout has {here}: rebuild it (cmake --build --preset release)")
    if any("{barkgen}" in w for p in chosen for s in p.steps for w in s):
        if not os.access(barkgen, os.X_OK):
            refuse(f"no sylva-barkgen at {barkgen}: build it or set $SYLVA_BARKGEN")
        binaries["{barkgen}"] = snapshot(barkgen, bin_dir, [], {2})  # no arguments: its usage, status 2
    for p in chosen:
        dirty = [d for d in source_trees.dirty(ROOT, p.sources, WHO, what=WHAT) if d not in RENDERED]
        if dirty:
            print(f"make: warning: {p.name}: {', '.join(d + '/' for d in dirty)} has uncommitted changes: recorded as "
                  "modified, so --check fails until the picture is made again from committed files", file=sys.stderr)
    entries = load_record(IMAGES)
    entries = {n: e for n, e in entries.items() if n in BY_NAME}
    failed, total = [], time.monotonic()
    for p in chosen:
        t0 = time.monotonic()
        print(f"make: {p.name} ...", flush=True)
        try:
            entry = make_one(p, binaries)
        except RuntimeError as e:
            print(f"make: {p.name} FAILED after {time.monotonic() - t0:.0f} s: {e}", flush=True)
            failed.append(p.name)
            continue
        entry["seconds"] = round(time.monotonic() - t0, 1)
        entries[p.name] = entry
        write_record(entries)
        print(f"make: {p.name}: {entry['size'][0]}×{entry['size'][1]}, {entry['bytes'] / 1000:.0f} kB, "
              f"{entry['seconds']:.1f} s", flush=True)
    print(f"make: {len(chosen) - len(failed)} of {len(chosen)} pictures in {time.monotonic() - total:.0f} s"
          + (f"; failed: {', '.join(failed)}" if failed else "; review them and commit docs/images/"))
    return 1 if failed else 0


def list_pictures():
    for p in PICTURES:
        print(f"{p.name}\n  shows:   {p.shows}\n  sources: {', '.join(d + '/' for d in p.sources)}"
              + (f"; recipe files {', '.join(p.files)}" if p.files else ""))
        for c in p.commands():
            print(f"  recipe:  {c}")
    for n, why in SKIPPED.items():
        print(f"{n}\n  not made here: {why}")
    return 0


def main():
    args = sys.argv[1:]
    if args in (["--check"],):
        return check()
    if args == ["--self-test"]:
        if importlib.util.find_spec("PIL") is None and os.path.realpath(sys.executable) != os.path.realpath(PY):
            os.execv(PY, [PY, os.path.abspath(__file__), *args])  # the picture cases need PIL (Debian's python3-pil)
        return self_test()
    if args == ["--list"]:
        return list_pictures()
    if args in (["-h"], ["--help"]) or any(a.startswith("-") for a in args):
        print(__doc__.strip())
        return 0 if args in (["-h"], ["--help"]) else 2
    return make(args)


if __name__ == "__main__":
    sys.exit(main())
