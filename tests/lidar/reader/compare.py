#!/usr/bin/env python3
"""Compare read_scan.mjs's output with the values a scan must hold.

    python3 compare.py expected.json decoded.json     (decoded.json may be '-')

expected.json is shaped like make_sample.py's: {"las": {...}, "ply": {...}}, each
with optional header fields and a "points" list. Every field an expected point
has must be in the decoded point: coordinates within half a millimetre (the LAS
grid is 1 mm), gps_time within 1 microsecond, normals and scan angles within
1e-6, all else equal. Only the first len(decoded points) expected points are
compared (read_scan.mjs prints at most 2000). Exits 1 on any mismatch.
Standard library only.
"""

import json
import sys

TOL = {"x": 5e-4, "y": 5e-4, "z": 5e-4, "gps_time": 1e-6, "scan_angle": 1e-6, "normal": 1e-6,
       "min": 5e-4, "max": 5e-4, "points_min": 5e-4, "points_max": 5e-4,
       "scale": 1e-12, "offset": 1e-9}
MAX_REPORTED = 10


def close(key, want, got):
    tol = TOL.get(key)
    if isinstance(want, list):
        return (isinstance(got, list) and len(got) == len(want)
                and all(close(key, w, g) for w, g in zip(want, got)))
    if tol is not None and isinstance(want, (int, float)) and isinstance(got, (int, float)):
        return abs(want - got) <= tol
    return want == got


class Report:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, name, problems):
        if problems:
            self.failed += 1
            print("FAIL %s" % name)
            for p in problems[:MAX_REPORTED]:
                print("     %s" % p)
            if len(problems) > MAX_REPORTED:
                print("     ... %d more" % (len(problems) - MAX_REPORTED))
        else:
            self.passed += 1
            print("ok   %s" % name)


def compare_section(report, name, want, got):
    if got is None:
        report.check(name, ["no %r section in the decoded output" % name])
        return
    header = []
    for key, w in want.items():
        if key == "points":
            continue
        if key not in got:
            header.append("%s: missing (want %r)" % (key, w))
        elif not close(key, w, got[key]):
            header.append("%s: want %r, got %r" % (key, w, got[key]))
    report.check("%s header (%s)" % (name, got.get("reader", "?")), header)

    want_points = want.get("points", [])
    got_points = got.get("points", [])
    n = min(len(want_points), want.get("count", len(want_points)), 2000)
    problems = []
    if len(got_points) != n:
        problems.append("want %d points printed, got %d" % (n, len(got_points)))
    worst = {}
    for i, (w, g) in enumerate(zip(want_points, got_points)):
        for key, wv in w.items():
            if key not in g:
                problems.append("point %d: %s missing" % (i, key))
                continue
            if key in TOL and isinstance(wv, (int, float)):
                worst[key] = max(worst.get(key, 0.0), abs(wv - g[key]))
            if not close(key, wv, g[key]):
                problems.append("point %d: %s want %r, got %r" % (i, key, wv, g[key]))
    fields = sorted({k for p in want_points[:1] for k in p})
    report.check("%s points: %d compared, fields %s" % (name, len(got_points), " ".join(fields)),
                 problems)
    if worst:
        print("     largest differences: %s"
              % ", ".join("%s %.3g" % kv for kv in sorted(worst.items())))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        want = json.load(f)
    decoded = sys.stdin if sys.argv[2] == "-" else open(sys.argv[2])
    got = json.load(decoded)
    report = Report()
    for section in ("las", "ply"):
        if section in want:
            compare_section(report, section, want[section], got.get(section))
    print("compare: %d passed, %d failed" % (report.passed, report.failed))
    sys.exit(1 if report.failed else 0)


if __name__ == "__main__":
    main()
