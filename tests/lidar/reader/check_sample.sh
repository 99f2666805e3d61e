#!/bin/sh
# Write a sample scan in Sylva's layout (make_sample.py), decode it with the npm
# readers (read_scan.mjs) and compare with the values it must hold (compare.py).
#   sh check_sample.sh [OUT_DIR]        (default: $TMPDIR/sylva-lidar-sample)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-${TMPDIR:-/tmp}/sylva-lidar-sample}
if [ ! -d "$here/node_modules/copc" ] || [ ! -d "$here/node_modules/three" ]; then
    (cd "$here" && npm ci --no-audit --no-fund)
fi
python3 "$here/make_sample.py" "$out"
node "$here/read_scan.mjs" "$out/sample.las" "$out/sample.ply" > "$out/decoded.json"
python3 "$here/compare.py" "$out/expected.json" "$out/decoded.json"
