#!/usr/bin/env bash
# Installs every Debian 12 package Sylva needs; installs packages only (building and running
# are separate steps). Idempotent: what is already installed is left alone.
#   deploy/setup.sh            build + test + runtime packages
#   deploy/setup.sh --runtime  runtime packages only (container image)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

lists=("$here/packages-runtime.txt")
case "${1:-}" in
  --runtime) ;;
  "") lists+=("$here/packages-build.txt") ;;
  *) echo "usage: $0 [--runtime]" >&2; exit 2 ;;
esac

# One entry a line; "a|b" is satisfied by either package installed, and installs a.
mapfile -t wanted < <(sed -e 's/#.*//' "${lists[@]}" | awk 'NF {print $1}' | sort -u)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for entry in "${wanted[@]}"; do
  IFS='|' read -r -a alternatives <<<"$entry"
  ok=0
  for p in "${alternatives[@]}"; do installed "$p" && { ok=1; break; }; done
  [ $ok -eq 1 ] || missing+=("${alternatives[0]}")
done
# node and npm that came with the machine (not Debian's) serve as well.
if command -v node >/dev/null && command -v npm >/dev/null; then
  kept=()
  for p in ${missing[@]+"${missing[@]}"}; do case "$p" in nodejs|npm) ;; *) kept+=("$p") ;; esac; done
  missing=(${kept[@]+"${kept[@]}"})
fi
# The npm packages of the tests (build + test set-up only), when their lock file is newer
# than what is installed.
npm_install() {
  [ -n "${1:-}" ] && return 0
  local sub dir
  for sub in tests/lidar/reader tests/gltf/reader; do
    dir="$here/../$sub"
    [ -f "$dir/package-lock.json" ] || continue  # a container's build stage has no tests/
    if [ ! -f "$dir/node_modules/.package-lock.json" ] || [ "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
      echo "setup: npm ci in $sub"
      (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    fi
  done
}
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#wanted[@]} packages are installed"
  npm_install "${1:-}"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: run as root (or install sudo)" >&2; exit 1; }
  SUDO=sudo
fi
echo "setup: installing ${missing[*]}"
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_install "${1:-}"
