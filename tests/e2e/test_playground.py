#!/usr/bin/env python3
"""End-to-end test of the playground page (GET /) in a real headless browser.

Starts `sylva serve --port 0` with an API token, waits for /readyz, checks the page's static
files (content types, no-cache, ETag and 304), then drives the page in headless Chromium
through chromedriver: the token pasted in the page (kept in localStorage), a render on
change, the frame's size, the service's error and field for an invalid value, an animated
GIF, the curl line and the benchmark tab. Screenshots go to --screenshots.

  test_playground.py --sylva BUILD/server/sylva --assets assets --screenshots DIR

Exit 0 passed, 1 failed, 77 skipped (chromium, chromedriver or selenium missing).
"""
import argparse
import json
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

SKIP = 77
TOKEN = "e2e-secret-token"


def skip(why):
    print(f"SKIP: {why} (apt-get install chromium chromium-driver python3-selenium; see deploy/packages-build.txt)")
    sys.exit(SKIP)


def find(names):
    for n in names:
        p = shutil.which(n) or (f"/usr/bin/{n}" if os.access(f"/usr/bin/{n}", os.X_OK) else None)
        if p:
            return p
    return None


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)
    print(f"ok: {what}")


class Server:
    """`sylva serve --port 0`: the port from its log line, its output kept."""

    def __init__(self, sylva, assets):
        env = {k: v for k, v in os.environ.items() if not k.startswith("SYLVA_")}
        env["SYLVA_API_TOKEN"] = TOKEN
        self.proc = subprocess.Popen([sylva, "--assets", assets, "serve", "--host", "127.0.0.1", "--port", "0"],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        self.log = []
        self.lines = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        self.port = None
        deadline = time.monotonic() + 30
        while self.port is None:
            left = deadline - time.monotonic()
            if left <= 0:
                raise Failure("the server printed no 'listening on' line in 30 s")
            try:
                line = self.lines.get(timeout=left)
            except queue.Empty:
                continue
            if line is None:
                raise Failure("the server exited before listening")
            m = re.search(r"listening on http://127\.0\.0\.1:(\d+)", line)
            if m:
                self.port = int(m.group(1))
        self.base = f"http://127.0.0.1:{self.port}"

    def _read(self):
        for line in self.proc.stdout:
            self.log.append(line)
            self.lines.put(line)
        self.lines.put(None)

    def wait_ready(self, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise Failure(f"the server exited ({self.proc.returncode}) before /readyz")
            try:
                with urllib.request.urlopen(self.base + "/readyz", timeout=2) as r:
                    if r.status == 200:
                        return
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            time.sleep(0.25)
        raise Failure(f"/readyz not 200 within {timeout} s")

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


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


def run_browser(server, chromium, chromedriver, shots):
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    profile = tempfile.mkdtemp(prefix="sylva-e2e-chromium-")
    opts = Options()
    opts.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1250",
              "--no-first-run", "--disable-extensions", f"--user-data-dir={profile}"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        driver = webdriver.Chrome(service=Service(executable_path=chromedriver), options=opts)
    except Exception as e:  # noqa: BLE001 - a browser that cannot start is a failure, with its reason
        shutil.rmtree(profile, ignore_errors=True)
        raise Failure(f"chromium did not start through chromedriver: {e}")
    driver.set_page_load_timeout(30)

    js = driver.execute_script
    counter = lambda name: int(js(f"return Number(document.body.dataset.{name} || 0)"))  # noqa: E731

    def shot(name):
        path = os.path.join(shots, name)
        driver.save_screenshot(path)
        print(f"screenshot: {path}")

    def wait(cond, what, timeout=30):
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

    def type_into(element_id, text):
        el = driver.find_element(By.ID, element_id)
        el.send_keys(Keys.CONTROL, "a")
        el.send_keys(text)
        check(el.get_attribute("value") == text, f"#{element_id} holds {text!r}")

    def frame():
        return js("const f = document.getElementById('frame');"
                  "return {src: f.currentSrc || f.src, w: f.naturalWidth, h: f.naturalHeight, complete: f.complete,"
                  " type: f.dataset.type || ''};")

    def error_box():
        return js("const e = document.getElementById('error');"
                  "return {visible: !e.hidden && e.offsetHeight > 0, text: e.textContent, field: e.dataset.field || ''};")

    def request_json():
        return json.loads(driver.find_element(By.ID, "request").get_attribute("value"))

    def rendered_after(renders_before, src_before):
        def cond():
            f = frame()
            return counter("renders") > renders_before and f["src"] != src_before and f["complete"] and f["w"] > 0 and f
        return cond

    try:
        # 1. The page loads; without the token its first render is refused with the reason.
        driver.get(server.base + "/")
        check(driver.title == "Sylva playground", f"the page's title is 'Sylva playground' ({driver.title!r})")
        for el in ("seed", "trees", "width", "height", "frame", "error", "request", "timing", "status", "token"):
            driver.find_element(By.ID, el)
        check(True, "the page has #seed #trees #width #height #frame #error #request #timing #status #token")
        js("localStorage.clear()")
        driver.refresh()
        wait(lambda: counter("errors") >= 1, "the first render to be refused (no token)")
        err = error_box()
        check(err["visible"] and "unauthorized" in err["text"], f"#error shows 'unauthorized' ({err['text']!r})")
        shot("01-unauthorized.png")

        # 2. Pasting the token renders; the token stays in localStorage across a reload.
        src0 = frame()["src"]
        type_into("token", TOKEN)
        f = wait(rendered_after(0, src0), "the first frame after the token")
        req = request_json()
        check((f["w"], f["h"]) == (req["image"]["width"], req["image"]["height"]) == (640, 360),
              f"the frame is the requested 640x360 ({f['w']}x{f['h']})")
        check(f["type"] == "image/png", f"the frame is a PNG ({f['type']})")
        check(not error_box()["visible"], "#error is hidden after a render")
        check(js("return localStorage.getItem('sylva.token')") == TOKEN, "the token is kept in localStorage")
        driver.refresh()
        check(driver.find_element(By.ID, "token").get_attribute("value") == TOKEN, "the token is restored after a reload")
        f = wait(rendered_after(0, ""), "a frame after the reload")
        timing = js("return [...document.querySelectorAll('#timing .timing-row')].map(r => r.dataset.name || 'total')")
        for phase in ("parse", "queue", "render", "encode"):
            check(phase in timing, f"#timing shows the Server-Timing phase {phase}")
        fps = driver.find_element(By.ID, "fps-value").text
        check(re.fullmatch(r"[0-9.]+", fps) is not None and float(fps) > 0, f"X-Sylva-FPS is shown ({fps})")
        check(re.fullmatch(r"[0-9.]+", driver.find_element(By.ID, "frame-ms").text) is not None, "X-Sylva-Frame-Ms is shown")
        shot("02-render.png")

        # 3. Changing the tree count renders again (debounced: one request for "10").
        renders, requests, src = counter("renders"), counter("requests"), frame()["src"]
        type_into("trees", "10")
        wait(rendered_after(renders, src), "a new frame after trees = 10")
        check(request_json()["forest"]["trees"] == 10, "#request has forest.trees = 10")
        check(counter("requests") - requests <= 2, f"typing '10' sent at most 2 requests ({counter('requests') - requests})")

        # 3b. The land: a terrain relief goes into the request and renders.
        renders, src = counter("renders"), frame()["src"]
        type_into("relief", "30")
        wait(rendered_after(renders, src), "a new frame after a terrain relief of 30 m")
        check(request_json().get("terrain") == {"relief_m": 30}, f"#request has terrain.relief_m = 30 ({request_json().get('terrain')})")
        type_into("relief", "0")  # level ground again: the next request leaves terrain out (checked in 4)

        # 4. A new size: the frame has it.
        renders, src = counter("renders"), frame()["src"]
        type_into("width", "480")
        type_into("height", "270")
        f = wait(lambda: rendered_after(renders, src)() and frame()["h"] == 270 and frame(), "a 480x270 frame")
        check((f["w"], f["h"]) == (480, 270), f"the frame is the requested 480x270 ({f['w']}x{f['h']})")
        check("terrain" not in request_json(), "level ground leaves terrain out of the request")
        shot("03-resized.png")

        # 5. Invalid values: the service's message and field appear in #error.
        errors = counter("errors")
        type_into("trees", "0")
        wait(lambda: counter("errors") > errors, "the refusal of trees = 0")
        err = wait(lambda: error_box()["visible"] and error_box(), "#error to show")
        check(err["field"] == "/forest/trees" and "/forest/trees" in err["text"],
              f"#error names the field /forest/trees ({err['text']!r})")
        check("invalid_scene" in err["text"], "#error shows the code invalid_scene")
        check(js("return document.getElementById('trees').classList.contains('refused')"), "#trees is marked as refused")
        shot("04-error-trees.png")
        type_into("trees", "10")
        errors = counter("errors")
        type_into("width", "5")
        wait(lambda: counter("errors") > errors and error_box()["field"] == "/image/width", "the refusal of width = 5")
        err = error_box()
        check(err["visible"] and "/image/width" in err["text"], f"#error names the field /image/width ({err['text']!r})")
        renders, src = counter("renders"), frame()["src"]
        type_into("width", "480")
        wait(rendered_after(renders, src), "a frame once the width is valid again")
        check(not error_box()["visible"], "#error is hidden once the request is valid")
        check(not js("return document.querySelector('#controls .refused')"), "no control is marked once the request is valid")

        # 6. An animated GIF.
        renders, src = counter("renders"), frame()["src"]
        driver.find_element(By.CSS_SELECTOR, "#format option[value='gif']").click()
        type_into("frames", "3")
        f = wait(lambda: rendered_after(renders, src)() and frame()["type"] == "image/gif" and frame(), "a GIF frame")
        req = request_json()
        check(req["output"] == {"format": "gif", "frames": 3, "fps": 12}, f"#request asks for a 3-frame gif ({req['output']})")
        check((f["w"], f["h"]) == (480, 270), f"the GIF is 480x270 ({f['w']}x{f['h']})")

        # 7. The orbit camera: position and target from angle, height and distance.
        renders, src = counter("renders"), frame()["src"]
        driver.find_element(By.CSS_SELECTOR, "#format option[value='png']").click()
        driver.find_element(By.CSS_SELECTOR, "#camera-mode option[value='orbit']").click()
        wait(rendered_after(renders, src), "a frame from the orbit camera")
        cam = request_json()["camera"]
        check(len(cam["position"]) == 3 and cam["target"] == [0, 4, 0], f"the orbit camera has a position and target ({cam})")
        check(not error_box()["visible"], "the orbit camera's request is valid")
        shot("05-orbit.png")

        # 7b. A ground-truth channel: the class mask of the tar bundle, drawn by the page in
        # its palette (sky, ground, trunk, branch, foliage, undergrowth).
        renders, src = counter("renders"), frame()["src"]
        driver.find_element(By.CSS_SELECTOR, "#channel option[value='class']").click()
        f = wait(lambda: rendered_after(renders, src)() and frame(), "the class channel")
        out = request_json()["output"]
        check(out.get("format") == "tar" and out.get("masks") == ["class"], f"#request asks for the bundle's class mask ({out})")
        check(f["type"] == "image/png" and f["w"] > 0, f"the class channel shows as a picture ({f})")
        colours = js("const f = document.getElementById('frame'); const c = document.createElement('canvas');"
                     "c.width = f.naturalWidth; c.height = f.naturalHeight; const x = c.getContext('2d'); x.drawImage(f, 0, 0);"
                     "const d = x.getImageData(0, 0, c.width, c.height).data; const s = new Set();"
                     "for (let i = 0; i < d.length; i += 4) s.add(d[i] + ',' + d[i + 1] + ',' + d[i + 2]); return [...s];")
        check(len(colours) >= 3 and all(c in ["120,170,230", "96,120,64", "120,72,40", "230,160,60", "60,190,70", "200,230,90"] for c in colours),
              f"the class picture holds the classes' colours only ({colours[:8]})")
        shot("06-class.png")
        renders, src = counter("renders"), frame()["src"]
        driver.find_element(By.CSS_SELECTOR, "#channel option[value='colour']").click()
        wait(rendered_after(renders, src), "the colour frame again")

        # 8. Copy as curl: the line renders the same request.
        driver.find_element(By.ID, "copy-curl").click()
        line = wait(lambda: driver.find_element(By.ID, "curl").text, "the curl line")
        check(line.startswith("curl -s -X POST") and "/v1/render" in line and f"Bearer {TOKEN}" in line,
              "the curl line posts to /v1/render with the token")
        curl = find(["curl"])
        if curl:
            out = subprocess.run(["bash", "-c", line.replace(" -o forest.png", " -o /dev/null -w '%{http_code} %{content_type}'")],
                                 capture_output=True, text=True, timeout=60)
            check(out.stdout.strip() == "200 image/png", f"the curl line renders a PNG ({out.stdout.strip()!r})")

        # 9. The benchmark tab: FPS against tree count with the paper's two columns.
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
        shot("06-benchmark.png")

        severe = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"
                  and "/v1/render" not in e.get("message", "")]  # refused renders log their status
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
        server = Server(args.sylva, args.assets)
        server.wait_ready(60)
        print(f"ok: the server is ready on {server.base} after {time.monotonic() - t0:.1f} s")
        check_static_files(server.base)
        run_browser(server, chromium, chromedriver, args.screenshots)
    except Failure as e:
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
