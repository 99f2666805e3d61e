#!/usr/bin/env python3
"""End-to-end still requests against two `sylva` binaries in one run, alternating, so a
before/after claim is measured on the same machine at the same time.

  tools/bench/compare_still.py OLD_SYLVA NEW_SYLVA [--counts 1,100,1000] [--repeats 5]
      [--format png] [--rounds 2]

Each binary serves on a free port (its own render worker, the embedded assets); per count
the benchmark's forest (bench/still.h: seed 1, 5 m apart, wind 4 m/s) at 1280×720 is
posted once to warm (growth cached where the binary caches it, targets made) and then
`repeats` times; the median wall time of a request (client side) is printed for both."""
import argparse
import http.client
import json
import math
import re
import statistics
import subprocess
import sys
import time


def scene(trees, width, height, fmt):
    side = max(20.0, 1.6 * math.sqrt(trees) * 5.0)
    s = {"seed": 1, "forest": {"trees": trees, "spacing": 5, "area": {"width": side, "depth": side}},
         "wind": {"strength": 4, "gustiness": 0.5}, "image": {"width": width, "height": height, "msaa": 1}}
    if fmt != "png":
        s["output"] = {"format": fmt}
    return json.dumps(s)


class Server:
    def __init__(self, binary):
        self.proc = subprocess.Popen([binary, "serve", "--port", "0", "--request-timeout", "600"], stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True)
        self.port = None
        deadline = time.time() + 180
        while time.time() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                break
            m = re.search(r"listening on http://[^:]+:(\d+)", line)
            if m:
                self.port = int(m.group(1))
                break
        if self.port is None:
            raise SystemExit(binary + ": did not start")
        while time.time() < deadline:  # ready once the worker has warmed its pipelines
            try:
                c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=5)
                c.request("GET", "/readyz")
                if c.getresponse().status == 200:
                    break
            except OSError:
                pass
            time.sleep(0.2)
        self.conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=600)

    def post(self, body):
        t = time.perf_counter()
        self.conn.request("POST", "/v1/render", body, {"Content-Type": "application/json"})
        r = self.conn.getresponse()
        data = r.read()
        if r.status != 200:
            raise SystemExit("HTTP %d: %s" % (r.status, data[:300]))
        return (time.perf_counter() - t) * 1000.0, dict(r.getheaders()).get("Server-Timing", "")

    def close(self):
        self.proc.terminate()
        self.proc.wait(30)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--counts", default="1,100,1000")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--format", default="png")
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=720)
    a = ap.parse_args()
    counts = [int(c) for c in a.counts.split(",")]
    servers = {"old": Server(a.old), "new": Server(a.new)}
    results = {k: {c: [] for c in counts} for k in servers}
    timing = {k: {} for k in servers}
    try:
        for _ in range(a.rounds):
            for c in counts:
                body = scene(c, a.width, a.height, a.format)
                for k in ("old", "new"):
                    servers[k].post(body)  # warm
                for _ in range(a.repeats):
                    for k in ("old", "new"):  # alternating
                        ms, st = servers[k].post(body)
                        results[k][c].append(ms)
                        timing[k][c] = st
    finally:
        for s in servers.values():
            s.close()
    print("| trees | %s ms (median) | %s ms (median) | ratio |" % ("old", "new"))
    print("|---:|---:|---:|---:|")
    for c in counts:
        o, n = statistics.median(results["old"][c]), statistics.median(results["new"][c])
        print("| %d | %.1f | %.1f | %.2f |" % (c, o, n, n / o))
    for k in ("old", "new"):
        for c in counts:
            print("%s %d trees, last Server-Timing: %s" % (k, c, timing[k][c]))


if __name__ == "__main__":
    sys.exit(main())
