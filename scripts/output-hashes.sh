#!/bin/bash
# Prints a SHA-256 of each sampler's output on a few fixed cases, so that a
# change meant to preserve behaviour (a refactoring) can be shown to do so:
# run it before and after and compare.
#   scripts/output-hashes.sh MESH_DIR [LEAVEN_CLI]
# MESH_DIR holds bunny.obj and armadillo.obj; LEAVEN_CLI defaults to build/bin/leaven.
set -euo pipefail
meshes=${1:?usage: output-hashes.sh MESH_DIR [LEAVEN_CLI]}
cli=${2:-$(cd "$(dirname "$0")/.." && pwd)/build/bin/leaven}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() { # name, output extension, then the subcommand with its options
  local name=$1 ext=$2
  shift 2
  "$cli" "$@" -o "$work/$name.$ext" -q
  # From POINT_DATA on: the image's field data holds the build's time.
  printf '%-28s %s\n' "$name" "$(python3 -c 'import hashlib, sys
data = open(sys.argv[1], "rb").read()
print(hashlib.sha256(data[max(data.find(b"POINT_DATA"), 0):]).hexdigest()[:16])' "$work/$name.$ext")"
}

for mesh in bunny armadillo; do
  m=$meshes/$mesh.obj
  [[ -f $m ]] || { echo "skipped $mesh: $m not found"; continue; }
  run "$mesh-surface" csv surface "$m" --normalize --scale 2 -d 0.02
  run "$mesh-surface-geodesic" csv surface "$m" --normalize --scale 2 -d 0.02 --norm geodesic
  run "$mesh-grid" csv grid "$m" --normalize --scale 2 -r 0.02 --signed-distance
  run "$mesh-grid-fcc-invert" csv grid "$m" --normalize --scale 2 -r 0.03 --lattice fcc --invert
  run "$mesh-grid-sdf" csv grid "$m" --normalize --scale 2 -r 0.02 --sdf-tolerance 1e-3
  run "$mesh-bluenoise" csv bluenoise "$m" --normalize --scale 2 -r 0.02
  run "$mesh-bluenoise-invert" csv bluenoise "$m" --normalize --scale 2 -r 0.03 --invert
  run "$mesh-bluenoise-relax" csv bluenoise "$m" --normalize --scale 2 -r 0.03 --relax
  run "$mesh-sdf" vtk sdf "$m" --normalize
done
