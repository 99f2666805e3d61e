#!/usr/bin/python3
"""Pictures side by side in one row on white, GAP pixels apart, as RGB (optimised PNG).

Usage: side_by_side.py OUT.png GAP IN.png...
"""
import sys

from PIL import Image


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__.strip())
    out, gap, inputs = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    images = [Image.open(p).convert("RGB") for p in inputs]
    width = sum(i.width for i in images) + gap * (len(images) - 1)
    sheet = Image.new("RGB", (width, max(i.height for i in images)), (255, 255, 255))
    x = 0
    for i in images:
        sheet.paste(i, (x, 0))
        x += i.width + gap
    sheet.save(out, optimize=True)
    print(f"wrote {out}: {len(images)} pictures, {sheet.width}×{sheet.height}")


if __name__ == "__main__":
    main()
