#!/usr/bin/env bash
# tools/lidar/picture.sh [OUT.png] — docs/images/lidar.png (the default OUT): an airborne scan
# of 1 ha with 500 trees (docs/lidar-stand.json as PLY and as the tar with the CHM), drawn by
# tools/lidar/picture.py.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=$(realpath -m "${1:-$root/docs/images/lidar.png}")
cd "$root"
sylva=${SYLVA:-build/release/server/sylva}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$sylva" render docs/lidar-stand.json -o "$tmp/scan.ply"
sed 's/"lidar": {/"output": {"format": "tar"}, "lidar": {/' docs/lidar-stand.json > "$tmp/tar.json"
"$sylva" render "$tmp/tar.json" -o "$tmp/scan.tar"
/usr/bin/python3 tools/lidar/picture.py "$tmp/scan.ply" "$tmp/scan.tar" "$out"
echo "wrote $out"
