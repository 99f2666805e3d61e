#!/usr/bin/env bash
# Renders a fixed set of scenes (every render path: MSAA and one sample, EXR aux outputs,
# tessellation, each foliage mode, per-element batching, bark choices, an animation, a
# camera close-up) with two `sylva` binaries and compares the files byte for byte.
# Usage: tools/check/same-output.sh OLD_SYLVA NEW_SYLVA [WORKDIR]
# Exit 0 when every output is identical; prints each scene's digest either way.
set -euo pipefail
old=$1 new=$2 work=${3:-$(mktemp -d)}
mkdir -p "$work/scenes" "$work/old" "$work/new"
scene() { printf '%s\n' "$2" > "$work/scenes/$1.json"; }
scene forest-png '{"seed": 7, "forest": {"trees": 40, "spacing": 6}, "image": {"width": 480, "height": 270}}'
scene forest-msaa '{"seed": 3, "forest": {"trees": 12}, "image": {"width": 320, "height": 180, "msaa": 4}}'
scene forest-exr '{"seed": 5, "forest": {"trees": 20}, "image": {"width": 320, "height": 180}, "output": {"format": "exr"}}'
scene tessellated '{"seed": 2, "forest": {"trees": 1, "species": [{"name": "oak"}]}, "camera": {"position": [3, 2.5, -4], "target": [0, 2.5, 0]}, "quality": {"tessellation": {"max_level": 8}}, "image": {"width": 320, "height": 240}}'
scene geometry '{"seed": 4, "forest": {"trees": 6}, "quality": {"foliage": "geometry"}, "image": {"width": 320, "height": 180}}'
scene billboard '{"seed": 4, "forest": {"trees": 6}, "quality": {"foliage": "billboard"}, "image": {"width": 320, "height": 180}}'
scene no-leaves '{"seed": 4, "forest": {"trees": 6}, "quality": {"foliage": "none", "batching": "per_element"}, "image": {"width": 320, "height": 180}}'
scene bark '{"seed": 9, "forest": {"trees": 1, "species": [{"name": "birch"}]}, "bark": {"exemplar": "plated", "tile_size": 128, "edge_colors": 3}, "image": {"width": 256, "height": 256}}'
scene windy-gif '{"seed": 11, "forest": {"trees": 3}, "wind": {"strength": 12}, "output": {"frames": 3, "fps": 6}, "image": {"width": 160, "height": 120}}'
scene lod '{"seed": 12, "forest": {"trees": 200, "spacing": 4}, "quality": {"lod": {"coarse_px": 12, "cull_px": 2}}, "light": {"sun_direction": [0.3, 0.4, 0.5], "haze": 0.004}, "image": {"width": 400, "height": 225}}'
status=0
for f in "$work"/scenes/*.json; do
    name=$(basename "$f" .json)
    ext=png
    grep -q '"exr"' "$f" && ext=exr
    grep -q '"frames"' "$f" && ext=gif
    "$old" render "$f" -o "$work/old/$name.$ext" >/dev/null 2>&1 || { echo "$name: the old binary failed"; status=1; continue; }
    "$new" render "$f" -o "$work/new/$name.$ext" >/dev/null 2>&1 || { echo "$name: the new binary failed"; status=1; continue; }
    a=$(sha256sum < "$work/old/$name.$ext" | cut -c1-16) b=$(sha256sum < "$work/new/$name.$ext" | cut -c1-16)
    if [ "$a" = "$b" ]; then echo "$name.$ext: same ($a)"; else echo "$name.$ext: DIFFERENT (old $a, new $b)"; status=1; fi
done
exit $status
