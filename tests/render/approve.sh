#!/usr/bin/env bash
# Approves the named goldens: copies OUT/NAME.actual.png, the image the last render test run
# produced, over tests/render/golden/NAME.png. Only the names given are approved; look at
# each actual image (and OUT/NAME.diff.png) first.
#
#   tests/render/approve.sh [--out OUT] NAME...   approve these goldens
#   tests/render/approve.sh [--out OUT]           list the goldens whose last run differed
#
# OUT defaults to $SYLVA_RENDER_OUT, else build/release/tests/render/out. A golden's last
# run differed when it has no golden yet, the sizes differ, or the run wrote NAME.diff.png
# (no older than NAME.actual.png: a diff left from an earlier failure does not count).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
golden_dir=$here/golden
out=${SYLVA_RENDER_OUT:-$(cd "$here/../.." && pwd)/build/release/tests/render/out}

usage() {
  sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

names=()
while [ $# -gt 0 ]; do
  case $1 in
    -o|--out)
      [ $# -ge 2 ] || { echo "approve.sh: $1 needs a folder" >&2; exit 2; }
      out=$2
      shift 2
      ;;
    -h|--help) usage; exit 0 ;;
    --) shift; names+=("$@"); break ;;
    -*) echo "approve.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done

# PNG width and height (the IHDR chunk: bytes 16 to 23, big-endian).
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{ printf "%dx%d", (($1*256+$2)*256+$3)*256+$4, (($5*256+$6)*256+$7)*256+$8 }'; }

# Why NAME's last run differed from its golden, or nothing when it matched.
difference() {
  local name=$1 actual=$out/$1.actual.png diff=$out/$1.diff.png golden=$golden_dir/$1.png
  if [ ! -f "$golden" ]; then
    echo "no golden yet"
  elif [ "$(png_size "$actual")" != "$(png_size "$golden")" ]; then
    echo "size $(png_size "$actual"), golden $(png_size "$golden")"
  elif [ -f "$diff" ] && ! [ "$actual" -nt "$diff" ]; then
    echo "differs, see $diff"
  fi
}

shopt -s nullglob
goldens=()
for f in "$golden_dir"/*.png; do goldens+=("$(basename "$f" .png)"); done

if [ ${#names[@]} -eq 0 ]; then
  usage
  echo
  actuals=("$out"/*.actual.png)
  if [ ${#actuals[@]} -eq 0 ]; then
    echo "no actual images in $out: run the render tests first"
    exit 1
  fi
  echo "goldens whose last run (in $out) differed:"
  n=0
  for f in "${actuals[@]}"; do
    name=$(basename "$f" .actual.png)
    why=$(difference "$name")
    if [ -n "$why" ]; then
      echo "  $name ($why)"
      n=$((n + 1))
    fi
  done
  [ "$n" -gt 0 ] || echo "  none"
  echo "nothing approved"
  exit 1
fi

# Every name is checked before anything is copied: all are approved, or none.
bad=0
for name in "${names[@]}"; do
  name=${name%.png}
  name=${name%.actual}
  if [ -z "$name" ] || [[ $name == */* ]]; then
    echo "approve.sh: '$name' is not a golden's name (goldens: ${goldens[*]:-none})" >&2
    bad=1
  elif [ ! -f "$out/$name.actual.png" ]; then
    if [ -f "$golden_dir/$name.png" ]; then
      echo "approve.sh: golden '$name' has no actual image in $out: run its render test first" >&2
    else
      echo "approve.sh: unknown golden '$name' (goldens: ${goldens[*]:-none})" >&2
    fi
    bad=1
  fi
done
[ "$bad" -eq 0 ] || { echo "nothing approved" >&2; exit 1; }

for name in "${names[@]}"; do
  name=${name%.png}
  name=${name%.actual}
  why=$(difference "$name")
  cp "$out/$name.actual.png" "$golden_dir/$name.png"
  echo "approved $name${why:+ ($why)}"
done
