#!/usr/bin/env bash
# Load and soak test of a real Sylva server on loopback (hey, from Debian).
#   tools/load/load-test.sh [SYLVA_BINARY]
# 1. Load: twice the render queue's capacity of concurrent clients (queue Q waiting + 1
#    rendering, so 2·(Q+1) workers) for LOAD_REQUESTS requests. Every answer must be 200, or
#    503 with Retry-After; the p99 latency of the accepted (200) ones must stay under
#    P99_LIMIT_S; the server must still be up and ready afterwards.
# 2. Soak: SOAK_REQUESTS requests at the queue's capacity; resident memory (VmRSS) after a
#    warm-up and at the end must differ by less than RSS_GROWTH_LIMIT_MB.
# Prints the numbers; exits non-zero on a broken rule.
set -euo pipefail
sylva=${1:-build/release/server/sylva}
queue=${QUEUE:-4}
load_requests=${LOAD_REQUESTS:-400}
soak_requests=${SOAK_REQUESTS:-3000}
p99_limit_s=${P99_LIMIT_S:-10}
rss_growth_limit_mb=${RSS_GROWTH_LIMIT_MB:-64}
command -v hey >/dev/null || { echo "load-test: hey is not installed (apt-get install hey)" >&2; exit 77; }

work=$(mktemp -d)
log=$work/server.log
port=$((20000 + RANDOM % 20000))
# More HTTP threads than clients: cpp-httplib holds a thread per open (keep-alive)
# connection, and a client beyond the threads waits for an idle one to time out (5 s).
"$sylva" serve --port "$port" --queue "$queue" --workers $((4 * (queue + 1))) --request-timeout 30 >"$log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true; wait $pid 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 1 240); do
  curl -sf "http://127.0.0.1:$port/readyz" >/dev/null 2>&1 && break
  kill -0 $pid 2>/dev/null || { cat "$log" >&2; echo "load-test: the server died while starting" >&2; exit 1; }
  sleep 0.5
done
rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$pid/status"; }
url="http://127.0.0.1:$port/v1/render"
echo '{"seed": 3, "forest": {"trees": 3}, "image": {"width": 160, "height": 90}}' >"$work/scene.json"
echo '{"seed": 4, "forest": {"trees": 60}, "image": {"width": 640, "height": 360}}' >"$work/heavy.json"

fail=0
# --- load ---------------------------------------------------------------------------
workers=$((2 * (queue + 1)))
hey -n "$load_requests" -c "$workers" -m POST -T application/json -D "$work/scene.json" -o csv "$url" >"$work/load.csv"
# A burst of heavier requests from curl, headers kept: every refusal carries Retry-After.
mkdir -p "$work/burst"
seq 1 $((2 * workers)) | xargs -P "$workers" -I{} curl -s -o /dev/null -D "$work/burst/{}.h" -X POST \
  -H 'Content-Type: application/json' --data @"$work/heavy.json" "$url"
refused=$(grep -l '^HTTP/1.1 503' "$work"/burst/*.h 2>/dev/null | wc -l)
with_retry=$(grep -l '^HTTP/1.1 503' "$work"/burst/*.h 2>/dev/null | xargs -r grep -il '^Retry-After:' | wc -l)
echo "burst: $((2 * workers)) heavy requests, $refused refused with 503, $with_retry of them with Retry-After"
[ "$refused" -gt 0 ] && [ "$refused" -eq "$with_retry" ] || { echo "burst: FAILED"; fail=1; }
python3 - "$work/load.csv" "$p99_limit_s" "$load_requests" <<'PY' || fail=1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
limit = float(sys.argv[2])
codes = {}
for r in rows:
    codes[r["status-code"]] = codes.get(r["status-code"], 0) + 1
ok = sorted(float(r["response-time"]) for r in rows if r["status-code"] == "200")
p99 = ok[min(len(ok) - 1, int(0.99 * len(ok)))] if ok else float("nan")
p50 = ok[len(ok) // 2] if ok else float("nan")
print(f"load: {len(rows)} requests, statuses {codes}, accepted p50 {p50:.3f} s, p99 {p99:.3f} s (limit {limit} s)")
bad = {c: n for c, n in codes.items() if c not in ("200", "503")}
if len(rows) != int(sys.argv[3]):
    bad["unanswered"] = int(sys.argv[3]) - len(rows)
if bad or not ok or p99 > limit:
    print(f"load: FAILED (other statuses {bad})")
    sys.exit(1)
PY
curl -sf "http://127.0.0.1:$port/readyz" >/dev/null || { echo "load: not ready after the load"; fail=1; }

# --- soak ---------------------------------------------------------------------------
hey -n 200 -c "$((queue + 1))" -m POST -T application/json -D "$work/scene.json" "$url" >/dev/null
start_kb=$(rss_kb)
t0=$(date +%s)
hey -n "$soak_requests" -c "$((queue + 1))" -m POST -T application/json -D "$work/scene.json" -o csv "$url" >"$work/soak.csv"
end_kb=$(rss_kb)
t1=$(date +%s)
ok=$(awk -F, 'NR > 1 && $7 == 200' "$work/soak.csv" | wc -l)
growth_mb=$(( (end_kb - start_kb) / 1024 ))
echo "soak: $soak_requests requests in $((t1 - t0)) s, $ok answered 200; RSS after warm-up $((start_kb / 1024)) MiB, at the end $((end_kb / 1024)) MiB (growth $growth_mb MiB, limit $rss_growth_limit_mb)"
[ "$growth_mb" -lt "$rss_growth_limit_mb" ] || { echo "soak: FAILED (resident memory grew)"; fail=1; }
kill -0 $pid || { echo "load-test: the server died"; fail=1; }
exit $fail
