#!/usr/bin/env bash
# Particles for an SPH simulation from one closed mesh, with the `leaven` command
# line: wall particles on its surface, fluid particles inside it (on a lattice
# and as blue noise), the lattice's quality and the mesh's signed distance field. Then it checks that every
# file holds what the summary line said, and that a bad value writes nothing.
#
# usage: Examples/CLI/sample.sh [MESH] [FOLDER]
#   MESH    a closed triangle mesh (.obj .off .ply .stl .vtk .vtp); by default the
#           camel of Debian's libcgal-demo package
#   FOLDER  where to write (default: leaven-sample)
# LEAVEN=/path/to/leaven picks the program (default: `leaven` on PATH, else
# build/bin/leaven of this source tree).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
leaven=${LEAVEN:-}
if [ -z "$leaven" ]; then
  if command -v leaven > /dev/null; then leaven=leaven; else leaven="$here/../../build/bin/leaven"; fi
fi
mesh=${1:-}
out=${2:-leaven-sample}
mkdir -p "$out"
fail() { echo "sample.sh: $*" >&2; exit 1; }

if [ -z "$mesh" ]; then
  archive=/usr/share/doc/libcgal-dev/data.tar.gz
  [ -f "$archive" ] || fail "no mesh given and no $archive (apt-get install libcgal-demo)"
  tar -xzf "$archive" -C "$out" data/meshes/camel.off
  mesh="$out/data/meshes/camel.off"
fi

# Lengths as fractions of the mesh's longest side; results in the mesh's own coordinates.
frame=(--normalize --output-frame input)
summary="$out/summary.txt"
: > "$summary"

# Wall (boundary) particles: Poisson-disk samples 0.01 apart, binary PLY with every array.
"$leaven" surface "$mesh" -o "$out/wall.ply" --min-distance 0.01 "${frame[@]}" | tee -a "$summary"
# Fluid on a face-centred cubic lattice, radius 0.01, legacy VTK (as SPlisHSPlasH writes it).
# A coarser field tolerance only changes the speed, never the particles.
"$leaven" grid "$mesh" -o "$out/fluid-fcc.vtk" --radius 0.01 --lattice fcc --sdf-tolerance 1e-2 \
  "${frame[@]}" | tee -a "$summary"
# Fluid as maximal blue noise, as CSV with full double precision.
"$leaven" bluenoise "$mesh" -o "$out/fluid-bluenoise.csv" --radius 0.01 --seed 1 "${frame[@]}" \
  | tee -a "$summary"
# How good the lattice is, measured against the mesh: nearest-neighbour distance over the
# spacing (read from the file's Spacing array), SPH density, and the largest gap random probes find.
"$leaven" quality "$out/fluid-fcc.vtk" --mesh "$mesh" -o "$out/fluid-fcc-quality.vtp" | tee -a "$summary"
# The signed distance field on a 48-cell image, for a look in ParaView.
"$leaven" sdf "$mesh" -o "$out/sdf.vti" --resolution 48 --tolerance 1e-2 | tee -a "$summary"

# --- checks ----------------------------------------------------------------
count() { sed -n "s/^leaven $1: \([0-9,]*\) .*/\1/p" "$summary" | tr -d ,; }
header() { head -c 65536 "$1" | tr -d '\0' | sed -n '1,/end_header\|^POINTS/p'; }

walls=$(count surface)
[ -n "$walls" ] && [ "$walls" -gt 1000 ] || fail "surface: $walls samples"
header "$out/wall.ply" | grep -qx "format binary_little_endian 1.0" || fail "wall.ply is not binary PLY"
header "$out/wall.ply" | grep -qx "property double x" || fail "wall.ply positions are not double"
header "$out/wall.ply" | grep -qx "property float Radius" || fail "wall.ply has no Radius"
[ "$(header "$out/wall.ply" | sed -n 's/^element vertex //p')" = "$walls" ] \
  || fail "wall.ply does not hold the $walls samples of the summary"

fcc=$(count grid)
[ -n "$fcc" ] && [ "$fcc" -gt 1000 ] || fail "grid: $fcc particles"
[ "$(head -n 1 "$out/fluid-fcc.vtk")" = "# vtk DataFile Version 4.2" ] || fail "fluid-fcc.vtk: not legacy 4.2"
header "$out/fluid-fcc.vtk" | grep -qx "POINTS $fcc double" || fail "fluid-fcc.vtk does not hold $fcc double points"

blue=$(count bluenoise)
[ -n "$blue" ] && [ "$blue" -gt 1000 ] || fail "bluenoise: $blue particles"
head -n 1 "$out/fluid-bluenoise.csv" | grep -q "^x,y,z,Radius" || fail "fluid-bluenoise.csv header"
[ "$(($(wc -l < "$out/fluid-bluenoise.csv") - 1))" = "$blue" ] || fail "fluid-bluenoise.csv rows"

ratio=$(sed -n 's/^leaven quality: .*MinimumSpacingRatio \([^,]*\),.*/\1/p' "$summary")
inside=$(sed -n 's/^leaven quality: .*FractionInside \([^,]*\),.*/\1/p' "$summary")
[ "$(count quality)" = "$fcc" ] || fail "quality: not the $fcc particles of the lattice"
[ "$ratio" = 1 ] || fail "quality: the lattice's minimum spacing ratio is $ratio, not 1"
[ "$inside" = 1 ] || fail "quality: a fraction $inside of the lattice inside the mesh, not 1"

dims=$(sed -n 's/^leaven sdf: \([0-9]*\) x \([0-9]*\) x \([0-9]*\) image.*/\1 \2 \3/p' "$summary")
read -r nx ny nz <<< "$dims"
grep -q "WholeExtent=\"0 $((nx - 1)) 0 $((ny - 1)) 0 $((nz - 1))\"" "$out/sdf.vti" \
  || fail "sdf.vti is not the $dims image of the summary"

# A bad value: a message, a non-zero exit, no file.
if "$leaven" grid "$mesh" -o "$out/bad.vtp" --radius -1 2> "$out/error.txt"; then
  fail "a negative radius was accepted"
fi
[ ! -e "$out/bad.vtp" ] || fail "a failed run wrote bad.vtp"
[ "$(wc -l < "$out/error.txt")" = 1 ] || fail "a failed run did not print one message"

echo "sample.sh: all checks passed ($walls wall samples, $fcc lattice and $blue blue-noise particles)"
