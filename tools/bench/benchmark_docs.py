#!/usr/bin/env python3
"""The benchmark numbers of the README, made from the reports that tools/bench/publish.sh
writes (docs/benchmark/lavapipe.json and lavapipe-ablations.json), and checked against them.

  benchmark_docs.py --write    rewrite the README's section between the benchmark markers
  benchmark_docs.py --check    fail when the README's section is not what the reports give,
                               or when any report's source_trees (the git tree hashes of
                               renderer/, shaders/ and assets/ it was built from) differ
                               from this checkout's, uncommitted changes included, or name
                               a modified tree
  benchmark_docs.py --self-test  the check on copies of the reports that name other trees

What the numbers describe is named by tree hashes, not by a commit: commits are rewritten when
work lands, a tree hash is the same wherever the same files are.
"""
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "check"))
import source_trees  # noqa: E402 - the shared tree-hash code, found through the path above
MAIN = os.path.join(ROOT, "docs", "benchmark", "lavapipe.json")
ABLATIONS = os.path.join(ROOT, "docs", "benchmark", "lavapipe-ablations.json")
STILL = os.path.join(ROOT, "docs", "benchmark", "lavapipe-still.json")
BATCH = os.path.join(ROOT, "docs", "benchmark", "lavapipe-batch.json")
REPORTS = (MAIN, ABLATIONS, STILL, BATCH)
README = os.path.join(ROOT, "README.md")
BEGIN = "<!-- benchmark numbers: made by tools/bench/publish.sh from docs/benchmark/*.json; do not edit -->"
END = "<!-- end of benchmark numbers -->"
DESCRIBED = ["renderer", "shaders", "assets"]  # the code the numbers describe


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def variant(report, name):
    return next((v for v in report["variants"] if v["name"] == name), None)


def f1(x):
    return f"{x:.1f}"


def pass_ms(row, name):
    """A pass's device ms of a row (pass_device_ms; reports before it: bake_device_ms)."""
    for p in row.get("pass_device_ms", []):
        if p["name"] == name:
            return p["ms"]
    return row.get("bake_device_ms", -1) if name == "impostor_bake" else -1


def passes(row, *names):
    """The device ms of these passes of a row together (0 for those that did not run)."""
    return sum(max(pass_ms(row, n), 0.0) for n in names)


def section(main, abl):
    paper = dict(zip(main["paper"]["counts"], zip(main["paper"]["gtx_980_ti"], main["paper"]["gtx_950m"])))
    orbit, fixed = variant(main, "default"), variant(main, "fixed_camera")
    fixed_rows = {r["trees"]: r for r in fixed["rows"]} if fixed else {}
    elements = variant(main, "elements_only")
    elements_rows = {r["trees"]: r for r in elements["rows"]} if elements else {}
    trees = ", ".join(f"{k}/ `{v[:12]}`" for k, v in sorted(main.get("source_trees", {}).items()))
    out = [f"Measured by `tools/bench/publish.sh` on the code of {trees} (git tree hashes: `git rev-parse HEAD:renderer`, …) on {main['device']} "
           f"({main['driver']}), CPU {main['cpu']}, LP_NUM_THREADS {main['lp_num_threads'] or 'unset'}, "
           f"{main['width']}×{main['height']}, {main['frames']} timed frames a row, {main['build_type']} build. "
           "**FPS (orbit)** is the default: the camera orbits the forest, every frame a new view "
           "that pays its LOD split, and its leaf-cloud impostor bake once the view has turned 4° "
           "from the last bake's — the column to read beside the paper's. "
           "**device ms** is split by pass: **bakes** (leaf-cloud impostors, whole trees), "
           "**shadow** (the sun's cascades and the ground occlusion map), **forest** (sky, ground, "
           "elements, clouds, trees drawn whole) and **tone map** (a full-screen pass only where the "
           "forest pass cannot write the 8-bit frame itself). "
           "**FPS (fixed)** keeps the first view for the whole row (the bake reused): the cost of "
           "re-rendering one still view. **by elements / whole**: trees drawn by their elements and "
           "drawn whole (tree-level detail, docs/forest-scale.md; the switch band counts both ways). "
           "**FPS (elements only)**: every tree by its elements (`quality.lod.tree_px` 0), the "
           "renderer without tree-level detail, to 1000 trees; **SSIM vs elements** compares the "
           "default frame with it. Rows of more than 1000 trees are seen from 120 m over the "
           "forest's corner.",
           "",
           "| trees | by elements / whole | elements | draw calls | primitives | clouds | FPS (orbit) | frame ms mean / p95 | ms a tree | pose ms | device ms | bakes | shadow | forest | tone map | FPS (fixed) | FPS (elements only) | SSIM vs elements | SSIM vs no-LOD | GTX 980 Ti | GTX 950M |",
           "|---:|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in orbit["rows"]:
        p1, p2 = (f"{paper[r['trees']][0]:.0f}", f"{paper[r['trees']][1]:.0f}") if r["trees"] in paper else ("", "")
        if not r["reached"]:
            out.append(f"| {r['trees']} | not reached within the time budget | | | | | | | | | | | | | | | | | | {p1} | {p2} |")
            continue
        fr = fixed_rows.get(r["trees"])
        fixed_fps = f1(fr["fps"]) if fr and fr["reached"] else "–"
        ssim = f"{r['ssim']:.3f}" if r["ssim"] >= 0 else "–"
        ssim_e = f"{r['ssim_elements']:.3f}" if r.get("ssim_elements", -1) >= 0 else "–"
        er = elements_rows.get(r["trees"])
        elements_fps = f1(er["fps"]) if er and er["reached"] else "–"
        per_tree = f"{r['frame_ms']['mean'] / r['trees']:.3f}"
        out.append(f"| {r['trees']} | {r.get('trees_by_elements', 0)} / {r.get('trees_whole', 0)} | {r['elements']} | {r['draw_calls']} | {r['primitives']} | {r['clouds']} | "
                   f"{f1(r['fps'])} | {f1(r['frame_ms']['mean'])} / {f1(r['frame_ms']['p95'])} | {per_tree} | {f1(r['cpu_ms']['pose'])} | "
                   f"{f1(r['device_ms'])} | {f1(passes(r, 'impostor_bake', 'far_tree_bake'))} | {f1(passes(r, 'shadow', 'ground_occlusion'))} | "
                   f"{f1(passes(r, 'forest'))} | {f1(passes(r, 'tone_map'))} | {fixed_fps} | {elements_fps} | {ssim_e} | {ssim} | {p1} | {p2} |")
    names = [v["name"] for v in abl["variants"][1:]]
    counts = ",".join(str(r["trees"]) for r in abl["variants"][0]["rows"])
    out += ["",
            f"Ablations (`sylva bench --ablations --no-fixed-camera --counts {counts} --frames {abl['frames']}`, orbit), "
            "FPS and ratio to the default of the same run:",
            "",
            "| trees | default | " + " | ".join(names) + " |",
            "|---:|---:|" + "---:|" * len(names)]
    for d in abl["variants"][0]["rows"]:
        cells = [f1(d["fps"]) if d["reached"] else "not reached"]
        for n in names:
            row = next((x for x in variant(abl, n)["rows"] if x["trees"] == d["trees"]), None)
            if row is None:
                cells.append("not run")
            elif not row["reached"]:
                cells.append("not reached")
            else:
                cells.append(f"{f1(row['fps'])} (×{row.get('fps_ratio', 0):.2f})")
        out.append(f"| {d['trees']} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def still_section(st):
    """The still benchmark's table (`sylva bench --still`), as bench::to_markdown writes it."""
    out = ["", f"Still requests (`sylva bench --still`, {st['width']}×{st['height']}, median of {st['repeats']}, ms; the forest "
           "repeated from the tree cache, **cold** grown again), by phase, and encode time (size) per format:", "",
           "| trees | end to end | cold | grow | plan | pose | upload | draw | readback | readback EXR | new size (readback) | PNG | JPEG | WebP | EXR |",
           "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in st["rows"]:
        if not r["reached"]:
            out.append(f"| {r['trees']} | not reached within the time budget |")
            continue
        enc = " | ".join(f"{f1(r['encode'][f]['ms'])} ({r['encode'][f]['bytes'] / 1000:.0f} KB)" for f in ("png", "jpeg", "webp", "exr"))
        out.append(f"| {r['trees']} | {f1(r['end_to_end_ms'])} | {f1(r['end_to_end_cold_ms'])} | {f1(r['grow_ms'])} | {f1(r['plan_ms'])} | "
                   f"{f1(r['pose_ms'])} | {f1(r['upload_ms'])} | {f1(r['draw_ms'])} | {f1(r['readback_ms'])} | {f1(r['readback_linear_ms'])} | "
                   f"{f1(r['new_size_ms'])} ({f1(r['new_size_readback_ms'])}) | {enc} |")
    if st["throughput"]:
        out += ["", "One replica's throughput over HTTP (PNG, the forest cached):", "",
                "| trees | concurrency | requests/s | p50 ms | p95 ms |", "|---:|---:|---:|---:|---:|"]
        for t in st["throughput"]:
            out.append(f"| {t['trees']} | {t['concurrency']} | {f1(t['requests_per_s'])} | {f1(t['p50_ms'])} | {f1(t['p95_ms'])} |")
    return "\n".join(out) + "\n"


def split_readme(text):
    a, b = text.find(BEGIN), text.find(END)
    if a < 0 or b < a:
        sys.exit(f"benchmark_docs: README.md lacks the markers {BEGIN!r} … {END!r}")
    return text[: a + len(BEGIN)] + "\n", text[a + len(BEGIN) + 1 : b], text[b:]


def checkout_trees():
    """The git tree hash of each described folder as it is in the working tree now, uncommitted
    changes included (tools/check/source_trees.py)."""
    return source_trees.checkout_trees(ROOT, DESCRIBED, "benchmark_docs")


def stale(here, reports):
    """Why the reports do not describe the checkout whose trees are `here` (empty: they do)."""
    failed = []
    for path, r in reports.items():
        name = os.path.relpath(path, ROOT)
        theirs = r.get("source_trees")
        if not isinstance(theirs, dict):
            failed.append(f"{name} names no source_trees: re-run tools/bench/publish.sh")
            continue
        for d in DESCRIBED:
            if theirs.get(d) != here[d]:
                why = "a tree with uncommitted changes" if str(theirs.get(d, "")).endswith("-modified") else theirs.get(d)
                failed.append(f"{name} was measured on {d}/ {why}, the checkout's {d}/ is {here[d]}: "
                              "the code the numbers describe changed; re-run tools/bench/publish.sh")
    return failed


def self_test():
    """The freshness check fails on reports that name another tree, a modified tree or none,
    and passes on reports that name the checkout's own."""
    here = checkout_trees()
    good = {"renderer": here["renderer"], "shaders": here["shaders"], "assets": here["assets"]}
    cases = [("the checkout's trees", dict(good), False),
             ("another renderer tree", dict(good, renderer="0" * 40), True),
             ("a modified shaders tree", dict(good, shaders=here["shaders"] + "-modified"), True),
             ("no assets tree", {k: v for k, v in good.items() if k != "assets"}, True),
             ("no source_trees at all", None, True)]
    bad = 0
    for what, trees, should_fail in cases:
        report = {} if trees is None else {"source_trees": trees}
        got = bool(stale(here, {MAIN: report}))
        if got != should_fail:
            print(f"FAIL: self-test: reports naming {what}: {'stale' if got else 'current'}, expected the other")
            bad += 1
    print(f"benchmark_docs: self-test {'passed' if not bad else 'FAILED'} ({len(cases)} cases)")
    return 1 if bad else 0


def main():
    mode = sys.argv[1] if len(sys.argv) > 1 else "--check"
    if mode == "--self-test":
        return self_test()
    main_r, abl, still = load(MAIN), load(ABLATIONS), load(STILL)
    with open(README, encoding="utf-8") as f:
        text = f.read()
    head, current, tail = split_readme(text)
    wanted = section(main_r, abl) + still_section(still)
    if mode == "--write":
        with open(README, "w", encoding="utf-8") as f:
            f.write(head + wanted + tail)
        print("benchmark_docs: README.md's benchmark section rewritten")
        return 0
    failed = [] if current == wanted else [
        "README.md's benchmark section is not what docs/benchmark/*.json give (tools/bench/benchmark_docs.py --write)"]
    here = checkout_trees()
    failed += stale(here, {path: load(path) for path in REPORTS})
    for f in failed:
        print("FAIL:", f)
    print(f"benchmark_docs: {'ok' if not failed else 'stale'} (the reports name {main_r.get('source_trees')}, the checkout has {here})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
