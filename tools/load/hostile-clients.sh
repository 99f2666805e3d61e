#!/usr/bin/env bash
# The hostile-client catalogue through the production topology: Debian's nginx with the
# very configuration of the Kubernetes sidecar (deploy/k8s/base/nginx.conf, ports and
# scratch paths mapped) in front of a real Sylva, both on loopback.
#   tools/load/hostile-clients.sh [SYLVA_BINARY]
# Header flood, endless request line, slow client, too many connections, oversize and
# chunked bodies; after each, a normal render through the proxy must still answer 200, and
# at the end the resident memory of Sylva and of nginx must be bounded (RSS_LIMIT_MB each).
# The cases that nginx must cut off (endless request line, slow client) are timed: a
# connection still open when the client gives up fails the case, with its time printed.
# Exit 0 passed, 1 failed, 77 skipped (nginx, curl or python3 missing; with
# SYLVA_REQUIRE_TOOLS=1 a missing tool fails instead).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
sylva=${1:-$root/build/release/server/sylva}
rss_limit_mb=${RSS_LIMIT_MB:-1024}
missing() {
  if [ "${SYLVA_REQUIRE_TOOLS:-0}" = 1 ]; then
    echo "FAIL: no $1 (deploy/packages-build.txt) and SYLVA_REQUIRE_TOOLS=1" >&2
    exit 1
  fi
  echo "SKIP: no $1 (deploy/packages-build.txt)"
  exit 77
}
nginx=$(command -v nginx || echo /usr/sbin/nginx)
[ -x "$nginx" ] || missing nginx
command -v curl >/dev/null 2>&1 || missing curl
command -v python3 >/dev/null 2>&1 || missing python3
[ -x "$sylva" ] || { echo "FAIL: no server binary at $sylva" >&2; exit 1; }
start=$(date +%s)

t=$(mktemp -d)
sylva_port=$((20000 + RANDOM % 10000))
proxy_port=$((30000 + RANDOM % 10000))
mkdir -p "$t/sylva.d"
sed -e "s|/tmp/|$t/|g" -e "s|/etc/nginx/sylva.d|$t/sylva.d|g" -e "s|127.0.0.1:8081|127.0.0.1:$sylva_port|" \
    -e "s|listen 8080;|listen 127.0.0.1:$proxy_port;|" -e "s|^worker_processes auto;|worker_processes 1;|" \
    -e "s|access_log /dev/stdout;|access_log $t/access.log;|" -e "s|error_log /dev/stderr warn;|error_log $t/error.log warn;|" \
    "$root/deploy/k8s/base/nginx.conf" >"$t/nginx.conf"
"$sylva" serve --port "$sylva_port" >"$t/sylva.log" 2>&1 &
sylva_pid=$!
cleanup() {
  [ -f "$t/nginx.pid" ] && kill "$(cat "$t/nginx.pid")" 2>/dev/null || true
  kill $sylva_pid 2>/dev/null || true
  wait $sylva_pid 2>/dev/null || true
  rm -rf "$t"
}
trap cleanup EXIT
"$nginx" -p "$t" -e "$t/error.log" -c "$t/nginx.conf"
for _ in $(seq 1 240); do
  curl -sf "http://127.0.0.1:$proxy_port/readyz" >/dev/null 2>&1 && break
  sleep 0.5
done
curl -sf "http://127.0.0.1:$proxy_port/readyz" >/dev/null || { cat "$t/sylva.log" "$t/error.log" >&2; echo "FAIL: not ready through the proxy"; exit 1; }
nginx_pids() { pgrep -f "nginx: (master|worker) process.*" -P "$(cat "$t/nginx.pid")" 2>/dev/null; cat "$t/nginx.pid"; }
rss_mb() { local s=0; for p in "$@"; do s=$((s + $(awk '/^VmRSS/ {print $2}' "/proc/$p/status" 2>/dev/null || echo 0))); done; echo $((s / 1024)); }
echo "start: Sylva RSS $(rss_mb $sylva_pid) MiB, nginx RSS $(rss_mb $(nginx_pids)) MiB"

rc=0
python3 - "$proxy_port" <<'PY' || rc=$?
import socket, sys, threading, time, json, urllib.request
port = int(sys.argv[1])
failed = []

def conn(timeout=15):
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    return s

def status_of(data):
    line = data.split(b"\r\n", 1)[0].decode(errors="replace")
    parts = line.split(" ")
    return int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else None

def exchange(payload, timeout=15):
    s = conn(timeout)
    try:
        s.sendall(payload)
        data = b""
        while True:
            try:
                chunk = s.recv(65536)
            except (ConnectionResetError, socket.timeout):
                break
            if not chunk:
                break
            data += chunk
            if b"\r\n\r\n" in data:
                break
        return status_of(data) if data else None
    finally:
        s.close()

def render_ok():
    body = json.dumps({"forest": {"trees": 1}, "image": {"width": 32, "height": 32}}).encode()
    req = urllib.request.Request(f"http://127.0.0.1:{port}/v1/render", data=body, headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return r.status

def case(name, expected, got, t0):
    dt = time.time() - t0
    ok = got in expected
    after = render_ok()
    print(f"{name}: answered {got} in {dt:.1f} s (expected {sorted(map(str, expected))}); next render {after}")
    if not ok or after != 200:
        failed.append(name)

# Header flood: 200 headers of 1 KiB (16 KiB of headers at most).
t0 = time.time()
hdrs = b"".join(b"X-Flood-%d: %s\r\n" % (i, b"a" * 1024) for i in range(200))
case("header flood", {400, 431, 494}, exchange(b"GET /healthz HTTP/1.1\r\nHost: x\r\n" + hdrs + b"\r\n"), t0)

# Endless request line: 1 MiB of path, never terminated. nginx answers 414 once the line
# outgrows large_client_header_buffers (8 KiB), at the latest it closes the connection at
# client_header_timeout (10 s); "closed" means nginx closed or reset it. A connection still
# open when the client gives up (20 s) was never cut off: the case fails, with its time.
t0 = time.time()
s = conn(timeout=20)
got = None
try:
    s.sendall(b"GET /" + b"a" * (1 << 20))
except (BrokenPipeError, ConnectionResetError):
    pass
except socket.timeout:
    got = "not cut off"
if got is None:
    try:
        got = status_of(s.recv(65536)) or "closed"
    except ConnectionResetError:
        got = "closed"
    except socket.timeout:
        got = "not cut off"
s.close()
elapsed = time.time() - t0
case("endless request line", {414, 400, "closed"}, got, t0)
if elapsed > 12:
    print(f"endless request line: FAILED: the connection was open for {elapsed:.1f} s (nginx's client_header_timeout is 10 s)")
    failed.append("endless request line (not cut off)")

# Slow client: one header byte every 2 s; client_header_timeout (10 s) ends it.
t0 = time.time()
s = conn(timeout=30)
got = None
try:
    s.sendall(b"GET /healthz HTTP/1.1\r\n")
    for _ in range(12):
        time.sleep(2)
        s.sendall(b"X")
    got = status_of(s.recv(65536)) or "closed"
except (BrokenPipeError, ConnectionResetError):
    got = "closed"
except socket.timeout:
    got = "not cut off"
s.close()
elapsed = time.time() - t0
case("slow client", {408, "closed"}, got, t0)
if elapsed > 25:
    print(f"slow client: FAILED: the connection was open for {elapsed:.1f} s (nginx's client_header_timeout is 10 s)")
    failed.append("slow client (not cut off)")

# Too many connections: 80 parallel renders from one address; limit_conn 32 answers 429.
t0 = time.time()
codes = []
lock = threading.Lock()
def one():
    body = b'{"forest": {"trees": 20}, "image": {"width": 320, "height": 180}}'
    try:
        c = exchange(b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: %d\r\nConnection: close\r\n\r\n" % len(body) + body, timeout=120)
    except OSError:
        c = "error"
    with lock:
        codes.append(c)
threads = [threading.Thread(target=one) for _ in range(80)]
for th in threads: th.start()
for th in threads: th.join()
tally = {c: codes.count(c) for c in set(codes)}
print(f"too many connections: {tally} in {time.time() - t0:.1f} s")
if not set(codes) <= {200, 429, 503} or 429 not in codes:
    failed.append("too many connections")
if render_ok() != 200:
    failed.append("too many connections (after)")

# Oversize body and chunked body.
t0 = time.time()
case("oversize body", {413}, exchange(b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 50000000\r\n\r\n{"), t0)
t0 = time.time()
chunk = b'{"forest": {"trees": 1}}'
got = exchange(b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n%x\r\n%s\r\n0\r\n\r\n" % (len(chunk), chunk), timeout=60)
# nginx buffers the chunked body and forwards it with a Content-Length: Sylva renders it.
case("chunked body (buffered by nginx)", {200}, got, t0)

print("FAILED: " + ", ".join(failed) if failed else "all hostile clients handled")
sys.exit(1 if failed else 0)
PY
s_mb=$(rss_mb $sylva_pid); n_mb=$(rss_mb $(nginx_pids))
echo "end: Sylva RSS $s_mb MiB, nginx RSS $n_mb MiB (limit $rss_limit_mb MiB each)"
kill -0 $sylva_pid || { echo "FAIL: Sylva died"; exit 1; }
[ "$s_mb" -lt "$rss_limit_mb" ] && [ "$n_mb" -lt "$rss_limit_mb" ] || { echo "FAIL: resident memory over the limit"; exit 1; }
echo "hostile-clients: wall time $(($(date +%s) - start)) s"
exit $rc
