#!/usr/bin/python3
"""Writes assets/terrain/valley.png: a 16-bit height map of a valley running north-south,
257 x 257 samples (at cell_m 2: 512 m square), black -> 0 m, white -> 60 m
(height_range_m [0, 60]). Its walls rise with the distance from the valley floor, a stream
bed wanders down it, and small ridges cross the slopes.

    /usr/bin/python3 tools/terrain/valley.py assets/terrain/valley.png
"""
import sys

import numpy as np
from PIL import Image

n = 257
i = np.arange(n, dtype=np.float64)
x, z = np.meshgrid(i - (n - 1) / 2, i - (n - 1) / 2)  # samples; rows are z
bed = 14.0 * np.sin(z / 37.0)                          # where the valley floor runs
d = np.abs(x - bed) / ((n - 1) / 2)
h = 48.0 * np.clip(d, 0, 1) ** 1.6 + 4.0 + 3.0 * np.sin(z / 23.0 + x / 31.0) * np.clip(d * 2, 0, 1)
h -= 2.5 * np.exp(-((x - bed) / 3.0) ** 2)             # the stream bed
h = np.clip(h, 0.0, 60.0)
Image.fromarray(np.round(h / 60.0 * 65535.0).astype(np.uint16)).save(sys.argv[1])
