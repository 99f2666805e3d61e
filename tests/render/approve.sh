#!/usr/bin/env bash
# Approves the images the last render test run produced as the new goldens. Look at them
# first: build/release/tests/render/out/*.actual.png.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=${1:-$here/../../build/release/tests/render/out}
shopt -s nullglob
n=0
for f in "$out"/*.actual.png; do
  name=$(basename "$f" .actual.png)
  cp "$f" "$here/golden/$name.png"
  echo "approved $name"
  n=$((n + 1))
done
[ "$n" -gt 0 ] || { echo "no actual images in $out: run the render tests first" >&2; exit 1; }
