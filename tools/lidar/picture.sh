#!/usr/bin/env bash
# docs/images/lidar.png: an airborne scan of 1 ha with 500 trees (docs/lidar-stand.json
# as PLY and as the tar with the CHM), drawn by tools/lidar/picture.py.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
sylva=${SYLVA:-build/release/server/sylva}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$sylva" render docs/lidar-stand.json -o "$tmp/scan.ply"
sed 's/"lidar": {/"output": {"format": "tar"}, "lidar": {/' docs/lidar-stand.json > "$tmp/tar.json"
"$sylva" render "$tmp/tar.json" -o "$tmp/scan.tar"
/usr/bin/python3 tools/lidar/picture.py "$tmp/scan.ply" "$tmp/scan.tar" docs/images/lidar.png
echo "wrote docs/images/lidar.png"
