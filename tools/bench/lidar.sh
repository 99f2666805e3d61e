#!/usr/bin/env bash
# The LiDAR benchmark: the two scans the README's numbers come from, run by the CLI on this
# machine, each line of the CLI's report printed (where the time goes: grow, pose, skin,
# build, cast, encode). Prints markdown; run on a quiet machine, repeat for the spread.
#   tools/bench/lidar.sh [REPEATS]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
sylva=${SYLVA:-build/release/server/sylva}
repeats=${1:-1}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Terrestrial: one tripod in the middle of the same 500-tree hectare, 0.055° steps from −45° to 60°.
cat > "$tmp/tls.json" <<'J'
{"seed": 7, "forest": {"trees": 500, "area": {"width": 100, "depth": 100}}, "wind": {"strength": 0},
 "lidar": {"scanner": "terrestrial", "positions": [[0, 1.5, 0]], "horizontal_step_deg": 0.055, "vertical_step_deg": 0.055,
           "elevation_deg": [-45, 60]}}
J
echo "sylva LiDAR benchmark: $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown) (renderer tree $(git rev-parse --short=12 HEAD:renderer 2>/dev/null || echo unknown))"
for run in $(seq "$repeats"); do
  for scan in docs/lidar-stand.json "$tmp/tls.json"; do
    echo "## $(basename "$scan") (run $run)"
    /usr/bin/time -f "wall %e s, peak memory %M KiB" "$sylva" render "$scan" -o "$tmp/scan.las" 2>&1 | sed 's/^/    /'
  done
done
