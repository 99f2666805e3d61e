#!/usr/bin/python3
"""docs/images/playground.png: the playground page (GET /) as it opens, after its first render.

Starts `sylva serve --host 127.0.0.1 --port 0` (no API token), waits for /readyz, opens the page
in headless Chromium through chromedriver (Selenium, as the page's end-to-end test does:
tests/e2e/browser_session.py; a 1400×1000 window), waits until the page has rendered once
(document.body.dataset.renders >= 1, at most 120 s), waits a second for the timings to settle,
saves a screenshot and stops the server.

Usage: playground_picture.py OUT.png  (the binary: $SYLVA, else build/release/server/sylva)
Needs chromium, chromedriver and python3-selenium (deploy/packages-build.txt).
"""
import os
import shutil
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tests", "e2e"))
from browser_session import Server, ServerError, chromium_driver, find  # noqa: E402 - found through the path above

RENDER_TIMEOUT_S = 120


def screenshot(base, out, chromium, chromedriver):
    driver, profile = chromium_driver(chromium, chromedriver, window="1400,1000")
    try:
        driver.get(base + "/")
        deadline = time.monotonic() + RENDER_TIMEOUT_S
        renders = 0
        while time.monotonic() < deadline:
            renders = driver.execute_script("return Number(document.body.dataset.renders || 0)")
            if renders >= 1:
                break
            time.sleep(0.2)
        else:
            raise ServerError(f"the page did not render within {RENDER_TIMEOUT_S} s (data-renders {renders})")
        time.sleep(1.0)
        if not driver.save_screenshot(out):
            raise ServerError("chromedriver saved no screenshot")
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip())
    out = os.path.abspath(sys.argv[1])
    sylva = os.environ.get("SYLVA") or os.path.join(ROOT, "build", "release", "server", "sylva")
    chromium, chromedriver = find(["chromium", "chromium-browser"]), find(["chromedriver"])
    if not chromium or not chromedriver:
        sys.exit("playground_picture: chromium and chromedriver are needed (apt-get install chromium chromium-driver)")
    server = Server(sylva)
    try:
        server.wait_ready(120)
        screenshot(server.base, out, chromium, chromedriver)
    finally:
        server.stop()
    print(f"wrote {out} ({server.base}/)")


if __name__ == "__main__":
    try:
        main()
    except ServerError as e:
        sys.exit(f"playground_picture: {e}")
