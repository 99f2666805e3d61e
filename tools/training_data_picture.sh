#!/bin/bash
# tools/training_data_picture.sh OUT.png — the ground-truth channels of one view side by side:
# colour, semantic class, tree id, camera-space normal and motion magnitude, all from one tar
# bundle (`sylva render scene.json -o x.tar`) of a 30-tree stand under the ground-truth preset.
set -euo pipefail
out=${1:-docs/images/training-data.png}
sylva=${SYLVA:-build/release/server/sylva}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/scene.json" <<J
{"seed": 7, "forest": {"trees": 30, "density": 600}, "image": {"width": 384, "height": 256},
 "camera": {"position": [-26, 9, -26], "target": [0, 9, 0]}, "wind": {"strength": 14, "gustiness": 0.6},
 "quality": {"preset": "ground_truth"},
 "output": {"frames": 2, "fps": 3, "channels": ["colour", "Z", "id", "class", "species", "normal", "motion"],
            "masks": ["id", "class", "normal"]}}
J
"$sylva" render "$work/scene.json" -o "$work/bundle.tar" > /dev/null
(cd "$work" && tar xf bundle.tar)
/usr/bin/python3 - "$work" "$out" <<'P'
import sys
import numpy as np
import OpenImageIO as oiio
from PIL import Image, ImageDraw
work, out = sys.argv[1], sys.argv[2]
key = "000001"  # the second frame: its motion is the wind's over 1/3 s
colour = Image.open(f"{work}/{key}.png").convert("RGB")
# sky, ground, trunk, branch, foliage, undergrowth (frame::SemanticClass)
palette = np.array([[120, 170, 230], [96, 120, 64], [120, 72, 40], [230, 160, 60], [60, 190, 70], [200, 220, 90]], np.uint8)
cls = Image.fromarray(palette[np.array(Image.open(f"{work}/{key}.class.png"))])
ids = np.array(Image.open(f"{work}/{key}.id.png")).astype(np.uint32)
hashed = np.stack([(ids * 97) % 200 + 55, (ids * 57) % 200 + 55, (ids * 151) % 200 + 55], -1).astype(np.uint8)
hashed[ids == 0] = 0
idimg = Image.fromarray(hashed)
normal = Image.open(f"{work}/{key}.normal.png").convert("RGB")
exr = oiio.ImageInput.open(f"{work}/{key}.exr")
names = list(exr.spec().channelnames)
mx = exr.read_image(0, 0, names.index("motion.X"), names.index("motion.X") + 1, oiio.FLOAT)[:, :, 0]
my = exr.read_image(0, 0, names.index("motion.Y"), names.index("motion.Y") + 1, oiio.FLOAT)[:, :, 0]
exr.close()
m = np.hypot(mx, my)
motion = Image.fromarray((np.clip(m / max(np.percentile(m, 99.5), 1e-6), 0, 1) * 255).astype(np.uint8)).convert("RGB")
panels = [("colour", colour), ("class", cls), ("id", idimg), ("normal", normal), ("motion", motion)]
sheet = Image.new("RGB", (sum(p.width for _, p in panels), colour.height))
x = 0
for name, p in panels:
    ImageDraw.Draw(p).text((6, p.height - 16), name, fill=(255, 255, 255))
    sheet.paste(p, (x, 0))
    x += p.width
sheet.save(out)
P
echo "wrote $out"
