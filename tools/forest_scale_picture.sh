#!/bin/bash
# tools/forest_scale_picture.sh OUT.png — forest scale in one picture: 100 000 trees seen from
# 120 m over the corner of their 1.5 km square (nearly all drawn whole, as impostors), and a
# 1200-tree stand seen from its edge twice, with tree-level detail (the default) and with
# every tree drawn by its elements (quality.lod.tree_px 0), to compare.
set -euo pipefail
out=${1:-docs/images/forest-scale.png}
sylva=${SYLVA:-build/release/server/sylva}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/big.json" <<J
{"seed": 2, "forest": {"trees": 100000, "area": {"width": 1518, "depth": 1518}}, "image": {"width": 1280, "height": 540},
 "camera": {"position": [-770, 120, -770], "target": [0, 0, 0], "far": 2500}}
J
stand() {
  cat > "$work/stand-$1.json" <<J
{"seed": 5, "forest": {"trees": 1200, "area": {"width": 166, "depth": 166}}, "image": {"width": 640, "height": 400},
 "camera": {"position": [-95, 14, -95], "target": [0, 8, 0]}, "quality": {"lod": $2}}
J
  "$sylva" render "$work/stand-$1.json" -o "$work/stand-$1.png" > "$work/stand-$1.txt"
}
"$sylva" render "$work/big.json" -o "$work/big.png" > "$work/big.txt"
stand default '{}'
stand elements '{"tree_px": 0}'
/usr/bin/python3 - "$work" "$out" <<'P'
import sys
from PIL import Image, ImageDraw
work, out = sys.argv[1], sys.argv[2]
big = Image.open(f"{work}/big.png").convert("RGB")
a = Image.open(f"{work}/stand-default.png").convert("RGB")
b = Image.open(f"{work}/stand-elements.png").convert("RGB")
canvas = Image.new("RGB", (1280, 540 + 400 + 28), (255, 255, 255))
canvas.paste(big, (0, 0))
canvas.paste(a, (0, 540 + 28))
canvas.paste(b, (640, 540 + 28))
d = ImageDraw.Draw(canvas)
d.text((8, 540 + 8), "1200 trees: tree-level detail (default)", fill=(0, 0, 0))
d.text((648, 540 + 8), "the same, every tree by its elements (tree_px 0)", fill=(0, 0, 0))
d.text((8, 8), "100 000 trees", fill=(255, 255, 255))
canvas.save(out, optimize=True)
P
cat "$work/big.txt" "$work/stand-default.txt" "$work/stand-elements.txt" | grep -E "^trees|^time"
echo "wrote $out"
