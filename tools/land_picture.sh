#!/bin/bash
# tools/land_picture.sh OUT.png — the land in one picture: a valley at dawn (the shipped
# height map assets/terrain/valley.png, spruce above 18 m, beech and oak on the valley
# floor, the sun by date and place at 06:15 in June), a forested slope at noon (a
# procedural relief of 70 m), a winter stand on rolling land from eye height (leaf-off
# broadleaves, undergrowth), and 100 000 trees on rolling land from 120 m.
set -euo pipefail
out=${1:-docs/images/land.png}
sylva=${SYLVA:-build/release/server/sylva}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
render() {
  echo "$2" > "$work/$1.json"
  "$sylva" render "$work/$1.json" -o "$work/$1.png" > /dev/null
}
render valley '{"seed": 11, "forest": {"trees": 400, "area": {"width": 300, "depth": 300}, "spacing": 5,
  "species": [{"name": "spruce", "elevation_m": [18, 60]}, {"name": "beech", "elevation_m": [0, 24]}, {"name": "oak", "elevation_m": [0, 14]}]},
 "terrain": {"height_map": {"asset": "valley", "cell_m": 2, "height_range_m": [0, 60]}},
 "light": {"sun": {"date": "2026-06-21", "time": "06:15", "utc_offset": 2, "latitude": 47.5, "longitude": 11.0}},
 "camera": {"position": [-20, 45, -245], "target": [0, 5, 0]}, "image": {"width": 640, "height": 360}}'
render slope '{"seed": 21, "forest": {"trees": 450, "area": {"width": 160, "depth": 160},
  "species": [{"name": "spruce", "weight": 2}, {"name": "fir"}, {"name": "beech"}]},
 "terrain": {"relief_m": 70, "scale_m": 450, "roughness": 0.45, "seed": 4},
 "light": {"sun": {"date": "2026-07-10", "time": "13:20", "utc_offset": 2, "latitude": 47.3, "longitude": 11.4}},
 "camera": {"position": [-40, 6, -140], "target": [0, 15, 0]}, "image": {"width": 640, "height": 360}}'
render winter '{"seed": 8, "forest": {"trees": 120, "density": 300, "season": "winter",
  "species": [{"name": "beech", "weight": 2}, {"name": "oak"}, {"name": "birch"}, {"name": "spruce"}]},
 "terrain": {"relief_m": 15, "scale_m": 250},
 "light": {"sun": {"date": "2026-01-15", "time": "12:30", "utc_offset": 1, "latitude": 50.0, "longitude": 10.0}},
 "camera": {"position": [-45, 4, -50], "target": [0, 8, 0]}, "image": {"width": 640, "height": 360}}'
render aerial '{"seed": 2, "forest": {"trees": 100000, "area": {"width": 1518, "depth": 1518}},
 "terrain": {"relief_m": 40, "scale_m": 600}, "image": {"width": 640, "height": 360},
 "camera": {"position": [-770, 120, -770], "target": [0, 0, 0], "far": 2500}}'
/usr/bin/python3 - "$work" "$out" <<'P'
import sys
from PIL import Image, ImageDraw
work, out = sys.argv[1], sys.argv[2]
canvas = Image.new("RGB", (1280, 720), (255, 255, 255))
labels = {"valley": "a valley at dawn (height map, sun 21 June 06:15)", "slope": "a slope at noon (relief 70 m)",
          "winter": "a winter stand on rolling land", "aerial": "100 000 trees on rolling land, from 120 m"}
d = ImageDraw.Draw(canvas)
for i, name in enumerate(["valley", "slope", "winter", "aerial"]):
    x, y = (i % 2) * 640, (i // 2) * 360
    canvas.paste(Image.open(f"{work}/{name}.png").convert("RGB"), (x, y))
    box = d.textbbox((x + 8, y + 8), labels[name])
    d.rectangle((box[0] - 3, box[1] - 3, box[2] + 3, box[3] + 3), fill=(255, 255, 255))
    d.text((x + 8, y + 8), labels[name], fill=(0, 0, 0))
canvas.save(out, optimize=True)
P
echo "wrote $out"
