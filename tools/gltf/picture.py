#!/usr/bin/env python3
"""docs/images/gltf.png: Sylva's own frame of a 100-tree stand beside three.js's drawing of the
same scene's glTF export through the file's camera, and the two tree silhouettes' overlap.

The images come from the glTF check's work folder (tests/gltf/check_export.py writes them):
    /usr/bin/python3 tests/gltf/check_export.py build/release/server/sylva /tmp/gltf-check
    /usr/bin/python3 tools/gltf/picture.py /tmp/gltf-check docs/images/gltf.png
"""
import os
import sys

from PIL import Image, ImageDraw

work, out = sys.argv[1], sys.argv[2]
panels = [("Sylva's frame (lavapipe)", "sylva_stand_still.png"),
          ("three.js, the exported .glb", "stand_inst.three.png"),
          ("silhouettes: white both, blue Sylva only, red three.js only", "stand_inst.iou.png")]
images = [Image.open(os.path.join(work, f)).convert("RGB") for _, f in panels]
w, h = images[0].size
label = 18
sheet = Image.new("RGB", (w * len(images), h + label), "white")
draw = ImageDraw.Draw(sheet)
for k, ((title, _), img) in enumerate(zip(panels, images)):
    sheet.paste(img.resize((w, h)), (k * w, label))
    draw.text((k * w + 6, 3), title, fill="black")
sheet.save(out, optimize=True)
print("wrote %s (%dx%d)" % (out, sheet.size[0], sheet.size[1]))
