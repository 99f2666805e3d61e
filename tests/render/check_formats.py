#!/usr/bin/python3
"""Every output format decoded by independent readers (Pillow for PNG, JPEG and WebP;
OpenImageIO's Python module for EXR) and compared with the 8-bit frame:

- PNG is lossless: an RGB file whose codes equal, within one step, the tone curve and sRGB
  applied here to the EXR's linear colour of the same frame (the device tone-maps; this
  checks it against the formula, written again in Python);
- JPEG and WebP at quality 90 are within PSNR_MIN dB of the PNG, and lower quality gives
  smaller files and a lower PSNR;
- EXR is lossless: every compression decodes to the same R, G, B, A, Z and id;
- the same request gives the same bytes, for every format.

Usage: check_formats.py SYLVA OUT_DIR"""
import json
import math
import os
import subprocess
import sys

from PIL import Image, ImageChops, ImageStat
import OpenImageIO as oiio

PSNR_MIN = 30.0  # dB at quality 90 on this 320×200 scene; measured 31.96 (JPEG) and 32.48 (WebP) with shadows, 36.4 and 37.2 on the grove at 1280×720 before them

sylva, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def render(scene, name):
    path = os.path.join(out, name)
    scene_path = path + ".json"
    with open(scene_path, "w") as f:
        json.dump(scene, f)
    subprocess.run([sylva, "render", scene_path, "-o", path], check=True, stdout=subprocess.DEVNULL)
    with open(path, "rb") as f:
        return path, f.read()


base = {"seed": 7, "forest": {"trees": 12, "spacing": 5, "species": [{"name": "oak"}, {"name": "birch"}]},
        "image": {"width": 320, "height": 200, "msaa": 1, "exposure": 1.3}}


def scene(**output):
    s = json.loads(json.dumps(base))
    s["output"] = output
    return s


png_path, png_bytes = render(scene(), "frame.png")
png = Image.open(png_path)
check(png.mode == "RGB", "PNG is RGB (alpha is opaque), got " + png.mode)
check(png.size == (320, 200), "PNG size %s" % (png.size,))
colours = len(set(png.getdata()))
check(colours > 500, "PNG is not flat: %d colours" % colours)

# The device's tone map against the formula applied to the EXR's linear colour.
exr_path, exr_bytes = render(scene(), "frame.exr")
exr = oiio.ImageInput.open(exr_path)
spec = exr.spec()
names = list(spec.channelnames)
check(names == ["R", "G", "B", "A", "Z", "id"], "EXR channels %s" % names)
linear = exr.read_image(0, 0, 0, 3, oiio.FLOAT)
exr.close()


def filmic(x):
    return x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)


def srgb8(v):
    c = min(max(filmic(max(v * base["image"]["exposure"], 0.0)), 0.0), 1.0)
    s = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1.0 / 2.4) - 0.055
    return int(math.floor(s * 255.0 + 0.5))


pixels = list(png.getdata())
worst, off = 0, 0
for y in range(spec.height):
    for x in range(spec.width):
        p = pixels[y * spec.width + x]
        for k in range(3):
            d = abs(p[k] - srgb8(float(linear[y][x][k])))
            worst = max(worst, d)
            off += d > 0
total = spec.width * spec.height * 3
check(worst <= 1, "PNG codes within one step of the tone curve of the EXR's linear colour (worst %d)" % worst)
# The PNG's codes come from the fragments' own colour in full precision (the forest pass
# tone-maps a one-sample 8-bit frame itself) through the sRGB target's own encoder (lavapipe's
# is an approximation within a step); the EXR holds the colour as half floats (11 bits of
# mantissa), so a code near a step's edge may round the other way: measured 6.4 % of samples
# one step apart on lavapipe (2.0 % with the transfer function in the shader), none more. A
# wrong exposure, curve or transfer function moves most codes.
check(off <= total // 10, "PNG codes equal to the formula's for 90 %% of samples (%d of %d differ)" % (off, total))


def psnr(a, b):
    stat = ImageStat.Stat(ImageChops.difference(a.convert("RGB"), b.convert("RGB")))
    mse = sum(r * r for r in stat.rms) / 3.0
    return float("inf") if mse == 0 else 10.0 * math.log10(255.0 ** 2 / mse)


for fmt, ext in (("jpeg", "jpg"), ("webp", "webp")):
    path, data = render(scene(), "frame." + ext)
    img = Image.open(path)
    check(img.format == fmt.upper(), "%s decodes as %s" % (ext, img.format))
    check(img.size == png.size, "%s size %s" % (ext, img.size))
    q90 = psnr(img, png)
    check(q90 >= PSNR_MIN, "%s at quality 90: PSNR %.2f dB >= %.1f" % (fmt, q90, PSNR_MIN))
    low_path, low = render(scene(quality=30), "low." + ext)
    q30 = psnr(Image.open(low_path), png)
    check(len(low) < len(data) and q30 < q90,
          "%s at quality 30: %d bytes (< %d), PSNR %.2f dB (< %.2f)" % (fmt, len(low), len(data), q30, q90))
    _, again = render(scene(), "again." + ext)
    check(again == data, "%s: the same request gives the same bytes" % fmt)

_, png_again = render(scene(), "again.png")
check(png_again == png_bytes, "png: the same request gives the same bytes")
_, exr_again = render(scene(), "again.exr")
check(exr_again == exr_bytes, "exr: the same request gives the same bytes")

# EXR: every lossless compression gives the same channels, bit for bit.
reference = None
for comp in ("none", "rle", "zips", "zip", "piz"):
    path, data = render(scene(exr_compression=comp), "c-%s.exr" % comp)
    f = oiio.ImageInput.open(path)
    got = f.spec().get_string_attribute("compression")
    rgba = f.read_image(0, 0, 0, 4, oiio.HALF).tobytes()
    z = f.read_image(0, 0, 4, 5, oiio.FLOAT).tobytes()
    ids = f.read_image(0, 0, 5, 6, oiio.UINT32).tobytes()
    f.close()
    check(got == comp, "EXR written with %s compression (file says %s), %d bytes" % (comp, got, len(data)))
    if reference is None:
        reference = (rgba, z, ids)
    else:
        check((rgba, z, ids) == reference, "EXR %s decodes to the same RGBA, Z and id as none" % comp)

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all format checks passed")
