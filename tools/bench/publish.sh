#!/usr/bin/env bash
# Measures the benchmark numbers the README and docs/benchmark/ show, in one run at a clean
# revision, and writes them: docs/benchmark/lavapipe.{json,md} (the paper's counts, orbit and
# fixed camera), docs/benchmark/lavapipe-ablations.{json,md}, docs/benchmark/lavapipe-still.{json,md}
# (the still benchmark: a request's cost by phase, HTTP throughput), docs/benchmark/lavapipe-batch.{json,md}
# (batch throughput against HTTP, the estimate against the measured time), docs/images/benchmark-lavapipe.svg
# and the README's benchmark section (tools/bench/benchmark_docs.py). Re-run it whenever the
# code the numbers describe changes; the fast test `benchmark_docs_are_current` fails until
# then. Commit what it writes.
#   tools/bench/publish.sh            (about 15 minutes on 2 cores with lavapipe)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then
  git status --short --untracked-files=no >&2
  echo "publish: the tree has changes; commit them first (the numbers must name a clean revision)" >&2
  exit 1
fi
cmake --preset release >/dev/null
cmake --build --preset release
sylva=build/release/server/sylva
"$sylva" bench --no-lod-max-trees 100 --time-budget 1800 \
  --json docs/benchmark/lavapipe.json --markdown docs/benchmark/lavapipe.md --svg docs/images/benchmark-lavapipe.svg
"$sylva" bench --ablations --no-fixed-camera --counts 1,10,100,100000 --frames 10 --time-budget 1800 \
  --json docs/benchmark/lavapipe-ablations.json --markdown docs/benchmark/lavapipe-ablations.md
"$sylva" bench --still --json docs/benchmark/lavapipe-still.json --markdown docs/benchmark/lavapipe-still.md
"$sylva" bench --batch-throughput --batch-trees 10,50,100 --batch-frames 24 --width 640 --height 360 \
  --json docs/benchmark/lavapipe-batch.json --markdown docs/benchmark/lavapipe-batch.md
python3 tools/bench/benchmark_docs.py --write
python3 tools/bench/benchmark_docs.py --check || true  # the reports name HEAD; committing them makes it current
echo "publish: done at $(git rev-parse --short=12 HEAD); review and commit docs/ and README.md"
