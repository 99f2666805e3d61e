#!/usr/bin/python3
"""docs/images/playground.png: the playground page (GET /) as it opens, after its first render.

Starts `sylva serve --host 127.0.0.1 --port 0` (no API token), waits for /readyz, opens the page
in headless Chromium through chromedriver (Selenium; the flags of tests/e2e/test_playground.py,
a 1400×1000 window), waits until the page has rendered once (document.body.dataset.renders >= 1,
at most 120 s), waits a second for the timings to settle, saves a screenshot and stops the server.

Usage: playground_picture.py OUT.png  (the binary: $SYLVA, else build/release/server/sylva)
Needs chromium, chromedriver and python3-selenium (deploy/packages-build.txt).
"""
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

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RENDER_TIMEOUT_S = 120


def find(*names):
    for n in names:
        p = shutil.which(n) or (f"/usr/bin/{n}" if os.access(f"/usr/bin/{n}", os.X_OK) else None)
        if p:
            return p
    return None


def start_server(sylva):
    env = {k: v for k, v in os.environ.items() if k != "SYLVA_API_TOKEN"}
    proc = subprocess.Popen([sylva, "serve", "--host", "127.0.0.1", "--port", "0"], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, env=env)
    lines = queue.Queue()

    def read():
        for line in proc.stdout:
            lines.put(line)
        lines.put(None)

    threading.Thread(target=read, daemon=True).start()
    deadline = time.monotonic() + 30
    while True:
        try:
            line = lines.get(timeout=max(deadline - time.monotonic(), 0.01))
        except queue.Empty:
            raise RuntimeError("the server printed no 'listening on' line in 30 s")
        if line is None:
            raise RuntimeError(f"the server exited ({proc.wait()}) before listening")
        m = re.search(r"listening on http://127\.0\.0\.1:(\d+)", line)
        if m:
            return proc, f"http://127.0.0.1:{m.group(1)}"


def wait_ready(proc, base, timeout=120):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"the server exited ({proc.returncode}) before /readyz")
        try:
            with urllib.request.urlopen(base + "/readyz", timeout=2) as r:
                if r.status == 200:
                    return
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            pass
        time.sleep(0.25)
    raise RuntimeError(f"/readyz not 200 within {timeout} s")


def stop(proc):
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def screenshot(base, out, chromium, chromedriver):
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="sylva-playground-picture-")
    opts = Options()
    opts.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1000",
              "--no-first-run", "--disable-extensions", f"--user-data-dir={profile}"):
        opts.add_argument(a)
    driver = webdriver.Chrome(service=Service(executable_path=chromedriver), options=opts)
    try:
        driver.set_page_load_timeout(30)
        driver.get(base + "/")
        deadline = time.monotonic() + RENDER_TIMEOUT_S
        renders = 0
        while time.monotonic() < deadline:
            renders = driver.execute_script("return Number(document.body.dataset.renders || 0)")
            if renders >= 1:
                break
            time.sleep(0.2)
        else:
            raise RuntimeError(f"the page did not render within {RENDER_TIMEOUT_S} s (data-renders {renders})")
        time.sleep(1.0)
        if not driver.save_screenshot(out):
            raise RuntimeError("chromedriver saved no screenshot")
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip())
    out = os.path.abspath(sys.argv[1])
    sylva = os.environ.get("SYLVA") or os.path.join(ROOT, "build", "release", "server", "sylva")
    chromium, chromedriver = find("chromium", "chromium-browser"), find("chromedriver")
    if not chromium or not chromedriver:
        sys.exit("playground_picture: chromium and chromedriver are needed (apt-get install chromium chromium-driver)")
    proc, base = start_server(sylva)
    try:
        wait_ready(proc, base)
        screenshot(base, out, chromium, chromedriver)
    finally:
        stop(proc)
    print(f"wrote {out} ({base}/)")


if __name__ == "__main__":
    try:
        main()
    except RuntimeError as e:
        sys.exit(f"playground_picture: {e}")
