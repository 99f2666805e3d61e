#!/usr/bin/env bash
# `nginx -t` of the proxy config (deploy/k8s/base/nginx.conf), alone and with the TLS
# overlay's tls.conf and a throw-away certificate; a broken config must fail the same check.
# Exit 0 passed, 1 failed, 77 skipped (no nginx).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
command -v nginx >/dev/null || [ -x /usr/sbin/nginx ] || { echo "SKIP: no nginx (deploy/packages-build.txt)"; exit 77; }
nginx=$(command -v nginx || echo /usr/sbin/nginx)
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
mkdir -p "$t/sylva.d" "$t/tls"
# The config's own paths (/tmp/, /etc/nginx/) mapped into the scratch folder.
map() { sed -e "s|/tmp/|$t/|g" -e "s|/etc/nginx/sylva.d|$t/sylva.d|g" -e "s|/etc/nginx/tls|$t/tls|g" "$1"; }
map "$root/deploy/k8s/base/nginx.conf" > "$t/nginx.conf"
nt() { "$nginx" -t -q -p "$t" -e stderr -c "$t/nginx.conf"; }
nt || { echo "FAIL: nginx -t of nginx.conf"; exit 1; }
echo "nginx: nginx.conf passes nginx -t"

openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=sylva.test \
  -keyout "$t/tls/tls.key" -out "$t/tls/tls.crt" 2>/dev/null
map "$root/deploy/k8s/overlays/tls/tls.conf" > "$t/sylva.d/tls.conf"
nt || { echo "FAIL: nginx -t of nginx.conf with the TLS overlay's tls.conf"; exit 1; }
echo "nginx: with overlays/tls/tls.conf passes nginx -t"

echo "client_max_body_size;" > "$t/sylva.d/broken.conf"
if nt 2>/dev/null; then echo "FAIL: a broken include passes nginx -t: the check cannot fail"; exit 1; fi
echo "nginx: a broken config fails nginx -t"
