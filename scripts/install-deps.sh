#!/usr/bin/env bash
# Installs what julia4d needs to build and test on Debian 12 (run as root). Installs nothing
# that is already there, so it is cheap to run again.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libglm-dev libyaml-cpp-dev libopenimageio-dev libpng-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libswresample-dev libmuparser-dev
  libtbb-dev libfmt-dev libcli11-dev libhwy-dev nlohmann-json3-dev catch2
  # the Python module (src/python/) and its tests (OpenImageIO's Python binding reads their EXRs,
  # IPython shows a frame as a notebook would)
  python3-dev pybind11-dev python3-numpy python3-openimageio python3-ipython
  # the render-farm tests: a local SLURM cluster and GNU parallel
  slurmctld slurmd slurm-client munge parallel
  # julia4d studio: its HTTP server, and the browser test (headless Chromium driven by selenium)
  libcpp-httplib-dev chromium chromium-driver python3-selenium
  # julia4d mesh / .vdb volumes (OpenVDB's headers need Boost's), and Blender as their reader in the tests
  libopenvdb-dev libboost-dev blender
  # the video banding test and scripts/measure-banding.py (decoding with the ffmpeg program)
  ffmpeg
  # the side-by-side timing against Mandelbulber2 (scripts/compare-mandelbulber.sh)
  mandelbulber2
  # julia4d bench --povray /usr/bin/povray: POV-Ray's julia_fractal beside the scene rows
  povray
  # .ci/run's fuzz stage: clang and libFuzzer (the sanitizer runtimes come with gcc-12 and clang)
  clang-14 libfuzzer-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
