#!/bin/bash
# tools/sky_picture.sh OUT.png — the sky and the air in one picture: the same grove from
# inside under the physical sky at its default sun, at sunset by date, time and place
# (light.sun: Munich, 21 June, 20:45 CEST), and under an overcast sky; below, the
# 100 000-tree forest from 120 m in clear air (light.visibility_km 30, the default) and in
# haze (5 km).
set -euo pipefail
out=${1:-docs/images/sky.png}
sylva=${SYLVA:-build/release/server/sylva}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
grove() {
  cat > "$work/$1.json" <<J
{"seed": 7, "forest": {"trees": 40, "spacing": 6, "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]},
 "image": {"width": 426, "height": 320}, "camera": {"position": [$2, 3, -40], "target": [0, 12, 0]}, "light": $3}
J
  "$sylva" render "$work/$1.json" -o "$work/$1.png" > /dev/null
}
grove noon -40 '{}'
grove sunset 40 '{"sun": {"date": "2026-06-21", "time": "20:45", "utc_offset": 2, "latitude": 48.14, "longitude": 11.58}}'
grove overcast -40 '{"sky": "overcast"}'
aerial() {
  cat > "$work/$1.json" <<J
{"seed": 2, "forest": {"trees": 100000, "area": {"width": 1518, "depth": 1518}}, "image": {"width": 640, "height": 300},
 "camera": {"position": [-770, 120, -770], "target": [0, 0, 0], "far": 2500}, "light": $2}
J
  "$sylva" render "$work/$1.json" -o "$work/$1.png" > /dev/null
}
aerial clear '{}'
aerial hazy '{"visibility_km": 5}'
/usr/bin/python3 - "$work" "$out" <<'P'
import sys
from PIL import Image, ImageDraw
work, out = sys.argv[1], sys.argv[2]
canvas = Image.new("RGB", (1280, 320 + 300 + 28), (255, 255, 255))
labels = {"noon": "physical sky (default)", "sunset": "sun: 21 June 20:45, Munich", "overcast": "overcast",
          "clear": "100 000 trees, visibility 30 km (default)", "hazy": "visibility 5 km"}
for i, name in enumerate(["noon", "sunset", "overcast"]):
    canvas.paste(Image.open(f"{work}/{name}.png").convert("RGB"), (i * 427, 0))
for i, name in enumerate(["clear", "hazy"]):
    canvas.paste(Image.open(f"{work}/{name}.png").convert("RGB"), (i * 640, 320 + 28))
d = ImageDraw.Draw(canvas)
for i, name in enumerate(["noon", "sunset", "overcast"]):
    box = d.textbbox((i * 427 + 8, 8), labels[name])
    d.rectangle((box[0] - 3, box[1] - 3, box[2] + 3, box[3] + 3), fill=(255, 255, 255))
    d.text((i * 427 + 8, 8), labels[name], fill=(0, 0, 0))
for i, name in enumerate(["clear", "hazy"]):
    d.text((i * 640 + 8, 320 + 8), labels[name], fill=(0, 0, 0))
canvas.save(out, optimize=True)
P
echo "wrote $out"
