"""What the playground's end-to-end test and its screenshot (tools/pictures/playground_picture.py)
share: `sylva serve --port 0` with its output kept, the port read from its log line, /readyz
awaited; and headless Chromium driven through chromedriver (Debian's chromium, chromium-driver
and python3-selenium)."""
import os
import queue
import re
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import urllib.error
import urllib.request


class ServerError(Exception):
    pass


def find(names):
    """The first of these programs on PATH or in /usr/bin, or None."""
    for n in names:
        p = shutil.which(n) or (f"/usr/bin/{n}" if os.access(f"/usr/bin/{n}", os.X_OK) else None)
        if p:
            return p
    return None


class Server:
    """`sylva serve --host 127.0.0.1 --port 0` (with `token` as SYLVA_API_TOKEN, or none): the
    port from its log line, its output kept in `log`."""

    def __init__(self, sylva, assets=None, token=None):
        env = {k: v for k, v in os.environ.items() if not k.startswith("SYLVA_")}
        if token:
            env["SYLVA_API_TOKEN"] = token
        argv = [sylva] + (["--assets", assets] if assets else []) + ["serve", "--host", "127.0.0.1", "--port", "0"]
        self.proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        self.log = []
        self.lines = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        self.port = None
        deadline = time.monotonic() + 120  # a cold first start on a loaded machine is slow
        while self.port is None:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ServerError("the server printed no 'listening on' line in 120 s")
            try:
                line = self.lines.get(timeout=left)
            except queue.Empty:
                continue
            if line is None:
                raise ServerError("the server exited before listening")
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
                raise ServerError(f"the server exited ({self.proc.returncode}) before /readyz")
            try:
                with urllib.request.urlopen(self.base + "/readyz", timeout=2) as r:
                    if r.status == 200:
                        return
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            time.sleep(0.25)
        raise ServerError(f"/readyz not 200 within {timeout} s")

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def chromium_driver(chromium, chromedriver, window="1400,1250", console=False):
    """Headless Chromium through chromedriver, with a profile of its own; returns (driver,
    profile folder), the folder for the caller to remove after driver.quit()."""
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="sylva-chromium-")
    opts = Options()
    opts.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", f"--window-size={window}",
              "--no-first-run", "--disable-extensions", f"--user-data-dir={profile}"):
        opts.add_argument(a)
    if console:
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        driver = webdriver.Chrome(service=Service(executable_path=chromedriver), options=opts)
    except Exception:
        shutil.rmtree(profile, ignore_errors=True)
        raise
    driver.set_page_load_timeout(30)
    return driver, profile
