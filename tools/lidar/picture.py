#!/usr/bin/env python3
"""docs/images/lidar.png: an airborne scan's point cloud coloured by tree id (oblique view,
lit by each point's normal) beside its canopy height model (CHM), from the files Sylva wrote.

Usage: picture.py SCAN.ply SCAN.tar OUT.png
"""
import io
import sys
import tarfile

import numpy as np
import OpenImageIO as oiio
from PIL import Image, ImageDraw


def read_ply(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    types = {"float": "<f4", "double": "<f8", "uchar": "u1", "ushort": "<u2", "uint": "<u4"}
    fields, count = [], 0
    for line in data[:end].decode().splitlines():
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            count = int(w[2])
        elif w[0] == "property":
            fields.append((w[2], types[w[1]]))
    return np.frombuffer(data, dtype=np.dtype(fields), count=count, offset=end)


def cloud_view(v, width, height):
    p = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(np.float64)
    n = np.stack([v["nx"], v["ny"], v["nz"]], axis=1)
    colour = np.stack([v["red"], v["green"], v["blue"]], axis=1).astype(np.float64)
    light = np.array([-0.4, -0.5, 0.77])
    shade = 0.45 + 0.55 * np.clip(n @ (light / np.linalg.norm(light)), 0, 1)
    a, e = np.radians(35.0), np.radians(38.0)  # turn about z, then look down at e from the south
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    r = (p - p.mean(axis=0)) @ rz.T
    right = r[:, 0]
    up = r[:, 1] * np.sin(e) + r[:, 2] * np.cos(e)
    toward = -r[:, 1] * np.cos(e) + r[:, 2] * np.sin(e)
    s = 0.92 * min(width / np.ptp(right), height / np.ptp(up))
    x = (width / 2 + s * right).astype(int)
    y = (height / 2 - s * up).astype(int)
    order = np.argsort(toward)  # far first, the nearest drawn last
    img = np.full((height, width, 3), 250.0)
    for dx in (0, 1):
        for dy in (0, 1):
            xx, yy = x[order] + dx, y[order] + dy
            ok = (xx >= 0) & (xx < width) & (yy >= 0) & (yy < height)
            img[yy[ok], xx[ok]] = colour[order][ok] * shade[order][ok, None]
    return Image.fromarray(np.clip(img, 0, 255).astype(np.uint8))


def chm_view(tar_path, size):
    with tarfile.open(tar_path) as t:
        tif = t.extractfile("000000.chm.tif").read()
    open("/tmp/sylva-chm.tif", "wb").write(tif)
    chm = oiio.ImageBuf("/tmp/sylva-chm.tif").get_pixels(oiio.FLOAT)[:, :, 0]
    top = max(float(chm.max()), 1.0)
    u = np.clip(chm / top, 0, 1)
    # A perceptual ramp: dark blue (open ground) through green to yellow (the tallest crowns).
    stops = np.array([[30, 30, 80], [40, 110, 140], [60, 170, 90], [190, 210, 60], [250, 240, 150]], float)
    idx = u * (len(stops) - 1)
    lo = np.floor(idx).astype(int).clip(0, len(stops) - 2)
    f = (idx - lo)[..., None]
    rgb = stops[lo] * (1 - f) + stops[lo + 1] * f
    img = Image.fromarray(rgb.astype(np.uint8)).resize((size, size), Image.NEAREST)
    d = ImageDraw.Draw(img)
    d.rectangle([8, size - 30, 230, size - 8], fill=(255, 255, 255))
    d.text((14, size - 26), "CHM 0 to %.0f m, %d x %d cells" % (top, chm.shape[1], chm.shape[0]), fill=(0, 0, 0))
    return img


def main():
    v = read_ply(sys.argv[1])
    left = cloud_view(v, 1000, 700)
    right = chm_view(sys.argv[2], 700)
    out = Image.new("RGB", (1700, 700), (255, 255, 255))
    out.paste(left, (0, 0))
    out.paste(right, (1000, 0))
    ImageDraw.Draw(out).text((12, 10), "%d points coloured by tree id" % len(v), fill=(0, 0, 0))
    out.save(sys.argv[3], optimize=True)


if __name__ == "__main__":
    main()
