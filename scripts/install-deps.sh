#!/usr/bin/env bash
# Installs every Debian 12 package that Leaven's build, tests and demo need.
# Run as root. Idempotent: a second run only checks that everything is there.
set -euo pipefail

packages=(
  # toolchain and test framework
  build-essential cmake ninja-build git libgtest-dev
  # the fuzz job: Clang with libFuzzer and its sanitizer runtimes (GCC's own
  # ASan, UBSan and TSan runtimes come with build-essential)
  clang-14 libclang-rt-14-dev
  # the format check (scripts/check-format.sh, ctest's Format.Check)
  clang-format-14
  # ParaView 5.11 (bundled VTK 9.2) and what its CMake config needs to resolve
  paraview paraview-dev python3-paraview
  libopenmpi-dev openmpi-bin libdouble-conversion-dev liblz4-dev zlib1g-dev libpng-dev
  libjpeg-dev libtiff-dev libfreetype-dev libglew-dev libgl2ps-dev libxml2-dev
  libutfcpp-dev libexpat1-dev liblzma-dev libx11-dev libgl-dev
  # command-line tool (option parsing)
  libcli11-dev
  # the plugin's GUI part (display defaults, help pages): ParaView's Qt client
  # libraries need Qt5's development packages and, through VTK, HDF5's and
  # NetCDF's; the help is built with qhelpgenerator and xmlpatterns
  qtbase5-dev qttools5-dev qttools5-dev-tools qtxmlpatterns5-dev-tools libqt5opengl5-dev
  libqt5svg5-dev libhdf5-dev libnetcdf-dev
  # geometry core
  libcgal-dev libeigen3-dev libtbb-dev libgmp-dev libmpfr-dev
  # rendering pictures without a display; meshes from a registry package for tests/demo
  xvfb xauth libcgal-demo
  # pvpython tests
  python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
