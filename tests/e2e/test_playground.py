#!/usr/bin/env python3
"""End-to-end test of the playground page (GET /) in a real headless browser.

Starts `sylva serve --port 0` with an API token, waits for /readyz, checks the page's static
files (content types, no-cache, ETag and 304), then drives the page in headless Chromium
through chromedriver: the form made from the scene schema, the token pasted in the page,
the service's species, the first picture and its one timing (Server-Timing's total), the
stand and the trees in view with their boxes, each ground-truth channel, every schema field
reachable under "All fields" with its range, enum, default and description (the schema
walked beside the form), a field no hand-written control covers (a species' age range)
changing the request and the picture, the service's error and field, A/B, orbit and dolly,
the request box, the job file, an animated GIF, the curl line and the benchmark tab.
Screenshots go to --screenshots.

  test_playground.py --sylva BUILD/server/sylva --assets assets --schema schema/scene.schema.json --screenshots DIR

Exit 0 passed, 1 failed, 77 skipped (chromium, chromedriver or selenium missing).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
import urllib.error
import urllib.request

from browser_session import Server, ServerError, chromium_driver, find

SKIP = 77
TOKEN = "e2e-secret-token"


def skip(why):
    print(f"SKIP: {why} (apt-get install chromium chromium-driver python3-selenium; see deploy/packages-build.txt)")
    sys.exit(SKIP)


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)
    print(f"ok: {what}")


def http(method, url, headers=None, body=None):
    req = urllib.request.Request(url, method=method, headers=headers or {}, data=body)
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, dict(r.headers), r.read()
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers), e.read()


def check_static_files(base):
    for path, ctype in (("/", "text/html"), ("/playground.js", "text/javascript"), ("/playground.css", "text/css")):
        status, headers, body = http("GET", base + path)
        check(status == 200, f"GET {path} without a token answers 200 (got {status})")
        check(headers.get("Content-Type", "").startswith(ctype), f"GET {path} is {ctype} ({headers.get('Content-Type')})")
        check(headers.get("Cache-Control") == "no-cache", f"GET {path} has Cache-Control: no-cache")
        etag = headers.get("ETag", "")
        check(re.fullmatch(r'"[0-9a-f]{16}"', etag) is not None, f"GET {path} has a strong ETag ({etag})")
        status, _, body304 = http("GET", base + path, {"If-None-Match": etag})
        check(status == 304 and not body304, f"GET {path} with If-None-Match answers 304")
    _, _, page = http("GET", base + "/")
    for link in (b"/openapi.json", b"/metrics", b"/healthz", b"/v1/render"):
        check(link in page, f"the page names {link.decode()}")
    status, _, _ = http("POST", base + "/v1/render", {"Content-Type": "application/json"}, b"{}")
    check(status == 401, f"POST /v1/render without the token is 401 (got {status})")


def schema_templates(schema):
    """Every field of the scene schema as a template pointer (array items as []), as the page's
    form must reach them; with each field's resolved schema."""
    defs = schema.get("$defs", {})

    def resolve(node):
        seen = set()
        while "$ref" in node and node["$ref"] not in seen:
            seen.add(node["$ref"])
            target = defs[node["$ref"].split("/")[-1]]
            node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
        return node

    out = {}

    def walk(node, tmpl):
        node = resolve(node)
        if tmpl:
            out[tmpl] = node
        if node.get("type") == "object" or "properties" in node:
            for k, v in node.get("properties", {}).items():
                walk(v, f"{tmpl}/{k}")
        elif node.get("type") == "array":
            items = resolve(node.get("items", {}))
            tuple_like = items.get("type") in ("number", "integer") and node.get("minItems") == node.get("maxItems")
            if items.get("type") == "object" and not tuple_like:
                for k, v in items.get("properties", {}).items():
                    walk(v, f"{tmpl}/[]/{k}")

    walk(schema, "")
    return out


def run_browser(server, chromium, chromedriver, shots, schema):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    try:
        driver, profile = chromium_driver(chromium, chromedriver, console=True)
    except Exception as e:  # noqa: BLE001 - a browser that cannot start is a failure, with its reason
        raise Failure(f"chromium did not start through chromedriver: {e}")

    js = driver.execute_script
    counter = lambda name: int(js(f"return Number(document.body.dataset.{name} || 0)"))  # noqa: E731

    def shot(name):
        path = os.path.join(shots, name)
        driver.save_screenshot(path)
        print(f"screenshot: {path}")

    def wait(cond, what, timeout=60):
        deadline = time.monotonic() + timeout
        last = None
        while time.monotonic() < deadline:
            try:
                last = cond()
                if last:
                    return last
            except Exception as e:  # noqa: BLE001 - keep polling while the page settles
                last = e
            time.sleep(0.1)
        raise Failure(f"timed out after {timeout} s waiting for {what} (last: {last!r})")

    def control(pointer, curated=False):
        sel = f'[data-pointer="{pointer}"]' + ("[data-curated]" if curated else "")
        root = "#curated-fields" if curated else "#schema-fields"
        return driver.find_element(By.CSS_SELECTOR, f"{root} {sel}")

    def type_into(element, text):
        element.send_keys(Keys.CONTROL, "a")
        element.send_keys(text if text else Keys.DELETE)
        check(element.get_attribute("value") == text, f"{element.get_attribute('data-pointer') or element.get_attribute('id')} holds {text!r}")

    def frame():
        return js("const f = document.getElementById('frame');"
                  "return {src: f.currentSrc || f.src, w: f.naturalWidth, h: f.naturalHeight, complete: f.complete,"
                  " type: f.dataset.type || '', view: f.dataset.view || ''};")

    def pixels_hash():
        return js("const f = document.getElementById('frame'); const c = document.createElement('canvas');"
                  "c.width = f.naturalWidth; c.height = f.naturalHeight; const x = c.getContext('2d'); x.drawImage(f, 0, 0);"
                  "const d = x.getImageData(0, 0, c.width, c.height).data; let h = 2166136261;"
                  "for (let i = 0; i < d.length; i += 7) h = Math.imul(h ^ d[i], 16777619) >>> 0; return h;")

    def error_box():
        return js("const e = document.getElementById('error');"
                  "return {visible: !e.hidden && e.offsetHeight > 0, text: e.textContent, field: e.dataset.field || ''};")

    def scene():
        return js("return window.sylvaPlayground.scene()")

    def request_json():
        return json.loads(driver.find_element(By.ID, "request").get_attribute("value"))

    def rendered_after(renders_before, src_before):
        """A new frame is shown and it is the scene as the form holds it now: a render of a
        keystroke before the last one ("4" of "40") or of a click before the edit does not
        count, however it races the next."""
        def cond():
            renders = counter("renders")  # first: the frame read after it is the one that render showed
            f = frame()
            settled = js("const p = window.sylvaPlayground;"
                         "return JSON.stringify(p.shown()) === JSON.stringify(p.scene())")
            return renders > renders_before and f["src"] != src_before and f["complete"] and f["w"] > 0 and settled and f
        return cond

    def timing_total():
        header = js("return window.sylvaPlayground.serverTiming()")
        m = re.search(r"total;dur=([0-9.]+)", header)
        return header, float(m.group(1)) if m else None

    try:
        # 1. The page loads; the form is made from the schema; without the token the first
        # render and the species list are refused with the reason.
        driver.get(server.base + "/")
        check(driver.title == "Sylva playground", f"the page's title is 'Sylva playground' ({driver.title!r})")
        js("localStorage.clear()")
        driver.refresh()
        wait(lambda: counter("errors") >= 1, "the first render to be refused (no token)")
        check(js("return document.body.dataset.form") == "ready", "the form is built from GET /openapi.json without a token")
        err = error_box()
        check(err["visible"] and "unauthorized" in err["text"], f"#error shows 'unauthorized' ({err['text']!r})")
        check("token" in driver.find_element(By.ID, "species-table").text, "the species list asks for the token")
        shot("01-unauthorized.png")

        # 2. Pasting the token: the service's species and the first picture, a stand of the
        # default mix at 450 stems/ha seen from its edge, from the tar bundle.
        src0 = frame()["src"]
        token = driver.find_element(By.ID, "token")
        token.send_keys(TOKEN)
        f = wait(rendered_after(0, src0), "the first frame after the token", timeout=90)
        req = request_json()
        check(req["forest"] == {"trees": 200, "density": 450} and "species" not in req["forest"],
              f"the first scene is 200 trees of the default mix at 450 stems/ha ({req['forest']})")
        check((f["w"], f["h"]) == (req["image"]["width"], req["image"]["height"]) == (800, 450), f"the frame is 800x450 ({f['w']}x{f['h']})")
        check(f["type"] == "image/png", f"the frame is a PNG ({f['type']})")
        sent = js("return window.sylvaPlayground.outgoing()")
        check(not sent["truth"] and "output" not in sent["scene"], "the first picture is asked for as written (no bundle)")
        status, _, body = http("GET", server.base + "/v1/species", {"Authorization": f"Bearer {TOKEN}"})
        species = json.loads(body)["species"]
        rows = js("return [...document.querySelectorAll('#species-table tr[data-species]')].map(r => [r.dataset.species, r.cells[1].textContent, r.cells[2].textContent])")
        check(rows == [[s["name"], s["common_name"], s["latin"]] for s in species] and len(rows) == 11,
              f"the species table lists the service's {len(species)} species with common and Latin names")
        ticked = js("return [...document.querySelectorAll('#species-table input[data-species]:checked')].map(i => i.dataset.species)")
        default_mix = [x["name"] for x in schema["properties"]["forest"]["properties"]["species"]["default"]]
        check(sorted(ticked) == sorted(default_mix), f"the default mix is ticked ({ticked})")
        header, total = timing_total()
        shown = driver.find_element(By.ID, "timing-total").text
        check(total is not None and shown == f"{total:.0f} ms on the server",
              f"the page's one timing is Server-Timing's total ({shown!r}, header total {total})")
        rows = js("return [...document.querySelectorAll('#timing .timing-row')].map(r => [r.dataset.name, parseFloat(r.querySelector('.dur').textContent)])")
        phases = sum(d for n, d in rows if n != "total")
        check(abs(phases - total) <= 1 + 0.01 * total, f"the phases shown add up to the total ({phases:.1f} against {total:.1f} ms)")
        for phase in ("parse", "plan", "queue", "grow", "render", "encode", "total"):
            check(phase in [n for n, _ in rows], f"#timing shows the Server-Timing phase {phase}")
        check("rendered in" not in driver.find_element(By.ID, "status").text, "the status carries no second timing")
        stems = float(js("return document.getElementById('stand').dataset.stemsPerHa"))
        check(abs(stems - 450) < 1, f"the stand figures show 450 stems/ha ({stems})")
        views = js("return [...document.querySelectorAll('#views button')].map(b => b.dataset.view)")
        check(views == ["colour", "id", "class", "species", "normal", "Z"], f"every channel is offered ({views})")
        driver.find_element(By.ID, "load-truth")
        check(True, "the trees in view offer to render with the ground truth")
        for dl in ("dl-answer", "dl-job", "dl-scene"):
            driver.find_element(By.ID, dl)
        check(True, "the downloads offer the PNG, the scene and the job file")
        shot("02-first-picture.png")

        # 3. A channel the plain answer lacks: the same scene again as the tar bundle (a tree
        # cache hit); then each channel, the boxes and the trees in view from it, no request more.
        renders, src, requests = counter("renders"), frame()["src"], counter("requests")
        driver.find_element(By.CSS_SELECTOR, "#views button[data-view='class']").click()
        f = wait(lambda: rendered_after(renders, src)() and frame()["view"] == "class" and frame(), "the class channel")
        check(counter("requests") == requests + 1, "the class channel took one request")
        sent = js("return window.sylvaPlayground.outgoing()")
        check(sent["truth"] and sent["scene"]["output"] == {"format": "tar", "masks": ["id", "class", "species", "normal", "Z"]},
              f"it asked for the tar bundle with every mask ({sent['scene'].get('output')})")
        check(js("return document.getElementById('with-truth').checked"), "ground truth is ticked from then on")
        check("cache hit" in timing_total()[0], "the bundle's forest came from the tree cache")
        colours = js("const f = document.getElementById('frame'); const c = document.createElement('canvas');"
                     "c.width = f.naturalWidth; c.height = f.naturalHeight; const x = c.getContext('2d'); x.drawImage(f, 0, 0);"
                     "const d = x.getImageData(0, 0, c.width, c.height).data; const s = new Set();"
                     "for (let i = 0; i < d.length; i += 4) s.add(d[i] + ',' + d[i + 1] + ',' + d[i + 2]); return [...s];")
        check(len(colours) >= 3 and all(c in ["120,170,230", "96,120,64", "120,72,40", "230,160,60", "60,190,70", "200,230,90"]
                                        for c in colours), f"the class picture holds the classes' colours only ({colours[:8]})")
        shot("03-class.png")
        requests = counter("requests")
        for view in ("id", "species", "normal", "Z", "colour"):
            driver.find_element(By.CSS_SELECTOR, f"#views button[data-view='{view}']").click()
            wait(lambda: frame()["view"] == view and frame()["complete"], f"the {view} channel")
        in_view = int(js("return Number(document.getElementById('trees-in-view').dataset.inView)"))
        check(20 < in_view <= 200, f"the metadata lists the trees in view ({in_view})")
        driver.find_element(By.ID, "show-boxes").click()
        boxes = int(js("return Number(document.getElementById('boxes').dataset.boxes || 0)"))
        check(boxes == in_view, f"the boxes of the trees in view are drawn over the picture ({boxes})")
        for dl in ("dl-png", "dl-exr", "dl-tar", "dl-json", "dl-job", "dl-scene"):
            driver.find_element(By.ID, dl)
        check(True, "the downloads offer PNG, EXR, the tar bundle, the metadata, the scene and the job file")
        check(counter("requests") == requests, "the other channels, the boxes and the trees in view sent no request")
        shot("03-boxes.png")
        driver.find_element(By.ID, "show-boxes").click()

        # 4. Every schema field is reachable under "All fields", with its type, range, enum,
        # default and description (each list given an item first, auto-render off meanwhile).
        driver.find_element(By.ID, "auto-render").click()
        js("document.getElementById('all-fields').open = true")
        for _ in range(4):  # lists inside new items appear once their parent item exists
            added = js("const b = [...document.querySelectorAll('#schema-fields .list')].filter(l => l.dataset.count === '0')"
                       ".map(l => l.querySelector(':scope > .list-head button[data-action=add]')).filter(Boolean);"
                       "b.forEach(x => x.click()); return b.length")
            if not added:
                break
        templates = schema_templates(schema)
        form = set(js("return window.sylvaPlayground.formTemplates()"))
        missing = [t for t in templates if t not in form]
        check(not missing, f"all {len(templates)} schema fields are in the form ({len(missing)} missing: {missing[:6]})")
        wrong = []
        for t, node in templates.items():
            c = js("const c = document.querySelector(`#schema-fields [data-schema=\"${arguments[0]}\"]`);"
                   "return c && {kind: c.dataset.kind, tag: c.tagName, min: c.getAttribute('min'), max: c.getAttribute('max'),"
                   " placeholder: c.getAttribute('placeholder'), title: c.title,"
                   " options: c.tagName === 'SELECT' ? [...c.options].map(o => o.value).filter(v => v !== '') : null}", t)
            if node.get("description") and node["description"] not in c["title"]:
                wrong.append(f"{t}: no description in its tooltip")
            if c["kind"] == "number":
                for k, a in (("minimum", "min"), ("maximum", "max")):
                    if k in node and float(c[a]) != float(node[k]):
                        wrong.append(f"{t}: {a} {c[a]} against the schema's {node[k]}")
                if "default" in node and (not c["placeholder"] or float(c["placeholder"]) != float(node["default"])):
                    wrong.append(f"{t}: placeholder {c['placeholder']!r} against the default {node['default']!r}")
            if c["kind"] == "enum" and c["options"] != [str(v) for v in node["enum"]]:
                wrong.append(f"{t}: options {c['options']} against the enum {node['enum']}")
            if c["kind"] == "boolean" and c["options"] != ["true", "false"]:
                wrong.append(f"{t}: a boolean without true and false")
        check(not wrong, f"every control has its field's range, enum, default and description ({wrong[:5]})")
        driver.find_element(By.ID, "reset-scene").click()
        check(request_json() == req, "Reset brings back the first scene")
        driver.find_element(By.ID, "auto-render").click()

        # 5. A field no hand-written control covers: the first species' age range, under
        # "All fields" > forest > species. The request and the picture change with it.
        renders, src = counter("renders"), frame()["src"]
        type_into(control("/forest/trees", curated=True), "40")
        wait(rendered_after(renders, src), "a frame of 40 trees")
        before = pixels_hash()
        js("document.getElementById('all-fields').open = true; document.querySelector('#schema-fields [data-pointer=\"/forest\"]').open = true")
        driver.find_element(By.CSS_SELECTOR, '#schema-fields .list[data-pointer="/forest/species"] button[data-action="from-default"]').click()
        check(len(scene()["forest"]["species"]) == len(default_mix), "the species list starts from the default mix")
        renders, src = counter("renders"), frame()["src"]
        age = control("/forest/species/0/age").find_elements(By.TAG_NAME, "input")
        type_into(age[0], "20")
        type_into(age[1], "30")
        f = wait(rendered_after(renders, src), "a frame after the age range")
        first = request_json()["forest"]["species"][0]
        check(first == {"name": default_mix[0], "age": [20, 30]}, f"#request has the first species' age [20, 30] ({first})")
        after = pixels_hash()
        check(after != before, "the picture changed with the age range")
        stand = json.loads(js("return JSON.stringify([...document.querySelectorAll('#stand tr')].map(r => [...r.cells].map(c => c.textContent)))"))
        young = next(r for r in stand if r and r[0] == default_mix[0])
        check(float(young[3].split("–")[1]) < 25, f"the stand's {default_mix[0]} are the young trees' heights ({young[3]} m)")
        shot("04-age-range.png")

        # 6. Invalid values: the service's message and field, the control marked.
        errors = counter("errors")
        type_into(control("/forest/trees", curated=True), "0")
        wait(lambda: counter("errors") > errors, "the refusal of trees = 0")
        err = wait(lambda: error_box()["visible"] and error_box(), "#error to show")
        check(err["field"] == "/forest/trees" and "invalid_scene" in err["text"], f"#error names /forest/trees ({err['text']!r})")
        check(js("return document.querySelector('#curated-fields [data-pointer=\"/forest/trees\"]').classList.contains('refused')"),
              "the curated forest.trees is marked as refused")
        check(js("return document.querySelector('#schema-fields [data-pointer=\"/forest/trees\"]').classList.contains('refused')"),
              "forest.trees under All fields is marked as refused")
        shot("05-error-trees.png")
        renders, src = counter("renders"), frame()["src"]
        type_into(control("/forest/trees", curated=True), "40")
        wait(rendered_after(renders, src), "a frame once the count is valid again")
        check(not error_box()["visible"] and not js("return document.querySelector('#controls .refused')"),
              "#error is hidden and nothing is marked once the request is valid")

        # 7. A/B: keep this picture as A, change the seed, see both and what differs.
        driver.find_element(By.ID, "keep-a").click()
        renders, src = counter("renders"), frame()["src"]
        type_into(control("/seed", curated=True), "8")
        wait(rendered_after(renders, src), "picture B (seed 8)")
        check(driver.find_element(By.ID, "figure-a").is_displayed() and driver.find_element(By.ID, "frame-a").get_attribute("src"),
              "picture A stays beside B")
        changed = js("return document.getElementById('ab-diff').dataset.changed")
        check(changed == "/seed", f"A/B names the changed field /seed ({changed!r})")
        shot("06-ab.png")
        driver.find_element(By.ID, "clear-a").click()

        # 8. Looking around: a drag orbits about the target, the wheel dollies; each a new still.
        cam = scene()["camera"]
        renders, src = counter("renders"), frame()["src"]
        wrap = driver.find_element(By.ID, "frame-wrap")
        ActionChains(driver).move_to_element(wrap).click_and_hold().move_by_offset(120, 0).move_by_offset(60, 20).release().perform()
        wait(rendered_after(renders, src), "a frame after the drag")
        moved = scene()["camera"]
        check(moved["target"] == cam["target"] and moved["position"] != cam["position"], f"the drag orbited the eye ({moved})")
        dist = lambda c: sum((p - t) ** 2 for p, t in zip(c["position"], c["target"])) ** 0.5  # noqa: E731
        check(abs(dist(moved) - dist(cam)) < 0.05 * dist(cam), "the orbit keeps the distance to the target")
        renders, src = counter("renders"), frame()["src"]
        requests = counter("requests")
        # Three steps in one burst, as a wheel turns: three calls through the driver could lie
        # further apart than the page's 250 ms debounce on a loaded machine.
        js("for (let i = 0; i < 3; i++)"
           " arguments[0].dispatchEvent(new WheelEvent('wheel', {deltaY: 100, bubbles: true, cancelable: true}))", wrap)
        wait(rendered_after(renders, src), "a frame after the wheel")
        dollied = scene()["camera"]
        check(dist(dollied) > 1.3 * dist(moved), f"the wheel dollied out ({dist(moved):.1f} -> {dist(dollied):.1f} m)")
        check(counter("requests") - requests == 1, f"three wheel steps sent one request ({counter('requests') - requests})")
        shot("07-orbit.png")

        # 9. The request box: an edit is the scene, the form follows.
        renders, src = counter("renders"), frame()["src"]
        box = driver.find_element(By.ID, "request")
        edited = dict(scene(), seed=11)
        box.send_keys(Keys.CONTROL, "a")
        box.send_keys(json.dumps(edited))
        wait(rendered_after(renders, src), "a frame after editing the request")
        check(control("/seed", curated=True).get_attribute("value") == "11", "the form shows the edited seed")

        # 10. The job file is the scene as a batch job the service accepts.
        job = json.loads(js("const a = document.getElementById('dl-job'); const x = new XMLHttpRequest();"
                            "x.open('GET', a.href, false); x.send(); return x.responseText"))
        check(job == {"scene": scene()}, "the job file holds the scene")
        status, _, body = http("POST", server.base + "/v1/estimate", {"Content-Type": "application/json", "Authorization": f"Bearer {TOKEN}"},
                               json.dumps(job).encode())
        check(status == 200 and json.loads(body).get("kind") == "job", f"the service estimates the job file ({status})")

        # 11. An animated GIF: no bundle for it, and the page says why.
        renders, src = counter("renders"), frame()["src"]
        type_into(control("/output/frames", curated=True), "3")
        f = wait(lambda: rendered_after(renders, src)() and frame()["type"] == "image/gif" and frame(), "a GIF frame")
        check(js("return window.sylvaPlayground.outgoing().truth") is False and "more than one picture" in driver.find_element(By.ID, "request-note").text,
              "the GIF is sent as written, the note says why there is no ground truth")
        check(js("return document.querySelectorAll('#views button').length") == 1, "only the colour view is offered for it")
        renders, src = counter("renders"), frame()["src"]
        type_into(control("/output/frames", curated=True), "")
        wait(lambda: rendered_after(renders, src)() and frame()["type"] == "image/png", "a PNG again")

        # 12. Copy as curl: the line renders the scene as written.
        driver.find_element(By.ID, "copy-curl").click()
        line = wait(lambda: driver.find_element(By.ID, "curl").text, "the curl line")
        check(line.startswith("curl -s -X POST") and "/v1/render" in line and f"Bearer {TOKEN}" in line,
              "the curl line posts to /v1/render with the token")
        curl = find(["curl"])
        if curl:
            out = subprocess.run(["bash", "-c", line.replace(" -o forest.png", " -o /dev/null -w '%{http_code} %{content_type}'")],
                                 capture_output=True, text=True, timeout=60)
            check(out.stdout.strip() == "200 image/png", f"the curl line renders a PNG ({out.stdout.strip()!r})")

        # 13. The benchmark tab: FPS against tree count with the paper's two columns.
        driver.find_element(By.ID, "tab-bench").click()
        check(driver.find_element(By.ID, "panel-bench").is_displayed(), "the benchmark tab shows")
        driver.find_element(By.ID, "bench-run").click()
        wait(lambda: js("return document.getElementById('bench-status').dataset.state") in ("done", "error"),
             "the benchmark to finish", timeout=60)
        check(js("return document.getElementById('bench-status').dataset.state") == "done",
              f"the benchmark ran ({driver.find_element(By.ID, 'bench-status').text}; "
              f"{driver.find_element(By.ID, 'bench-error').text})")
        points = js("return Object.fromEntries([...document.querySelectorAll('#bench-chart g[data-series]')]"
                    ".map(g => [g.dataset.series, Number(g.dataset.points)]))")
        check(points == {"sylva": 3, "gtx980": 7, "gtx950": 7}, f"the chart has 3 measured and 2x7 paper points ({points})")
        rows = len(driver.find_elements(By.CSS_SELECTOR, "#bench-table tbody tr"))
        check(rows == 3, f"the table has 3 rows ({rows})")
        shot("08-benchmark.png")

        severe = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"
                  and "/v1/" not in e.get("message", "")]  # refused requests log their status
        check(not severe, f"no script errors in the console ({severe})")
    except Exception:
        try:
            shot("failure.png")
            for e in driver.get_log("browser"):
                print("browser:", e.get("level"), e.get("message"))
        except Exception:  # noqa: BLE001
            pass
        raise
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sylva", required=True)
    ap.add_argument("--assets", required=True)
    ap.add_argument("--screenshots", required=True)
    ap.add_argument("--schema", required=True, help="schema/scene.schema.json, walked against the page's form")
    args = ap.parse_args()

    chromium = find(["chromium", "chromium-browser", "google-chrome"])
    chromedriver = find(["chromedriver"])
    if not chromium:
        skip("no chromium")
    if not chromedriver:
        skip("no chromedriver")
    try:
        import selenium  # noqa: F401
    except ImportError:
        skip(f"no selenium for {sys.executable}")
    if not os.access(args.sylva, os.X_OK):
        print(f"FAIL: no executable {args.sylva}")
        return 1
    os.makedirs(args.screenshots, exist_ok=True)

    t0 = time.monotonic()
    server = None
    try:
        server = Server(args.sylva, args.assets, TOKEN)
        server.wait_ready(60)
        print(f"ok: the server is ready on {server.base} after {time.monotonic() - t0:.1f} s")
        check_static_files(server.base)
        with open(args.schema, encoding="utf-8") as f:
            schema = json.load(f)
        run_browser(server, chromium, chromedriver, args.screenshots, schema)
    except (Failure, ServerError) as e:
        print(f"FAIL: {e}")
        if server:
            print("server log (last 40 lines):")
            sys.stdout.writelines("  " + line for line in server.log[-40:])
        return 1
    finally:
        if server:
            server.stop()
    print(f"PASS in {time.monotonic() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
