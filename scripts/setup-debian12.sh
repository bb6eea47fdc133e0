#!/usr/bin/env bash
# @brief Installs every Debian 12 package pomeseg needs to build, test and run (idempotent; run as root).
#
# Usage: scripts/setup-debian12.sh            (quiet when everything is already installed)
#        POMESEG_SETUP_VERBOSE=1 scripts/setup-debian12.sh
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  # GUI: Qt 6 widgets + OpenGL, the xcb platform plugin, fonts
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-qpa-plugins libgl-dev fonts-dejavu-core
  # 3D, point clouds, planning, images
  libvtk9-dev libpcl-dev libompl-dev libopencv-dev libeigen3-dev libfcl-dev libccd-dev libtbb-dev
  # utilities
  nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev libnanoflann-dev libtinyxml2-dev
  # SHA-256 of batch inputs (provenance records)
  libssl-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # the libFuzzer target (clang with its sanitizer runtimes); the code style check (build_format)
  clang libclang-rt-14-dev clang-format
  # rendering without a GPU: X virtual framebuffer + Mesa llvmpipe
  xvfb xauth libgl1-mesa-dri mesa-utils
  # packaging
  dpkg-dev file
  # interop tests against the programs labellers use: CloudCompare's command line
  cloudcompare
  # batch runs on a cluster: the tests start a one-node Slurm (slurmctld, slurmd, munged) on loopback
  slurm-wlm munge
  # the documented Snakemake workflow (docs/examples/Snakefile) is tested with the real snakemake
  snakemake
  # ROS 1 (the Sawyer's Intera interface, RealSense topics and .bag recordings; CMake option
  # POMESEG_WITH_ROS): roscore, roscpp, actionlib, the message packages, the message generators
  # (control_msgs is generated at build time), LZ4 / BZ2 for bag chunks, and the Python rosbag
  # the tests write RealSense-layout bags with
  ros-core-dev python3-roslaunch libroscpp-dev libactionlib-dev libactionlib-msgs-dev libsensor-msgs-dev
  libtrajectory-msgs-dev libgeometry-msgs-dev libstd-msgs-dev ros-message-generation python3-gencpp
  libroslz4-dev libbz2-dev python3-rosbag python3-genpy python3-sensor-msgs python3-std-msgs python3-geometry-msgs
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  [[ -n ${POMESEG_SETUP_VERBOSE:-} ]] && echo "setup-debian12.sh: all ${#packages[@]} packages already installed"
  exit 0
fi

if [[ ${EUID} -ne 0 ]]; then
  echo "setup-debian12.sh: ${#missing[@]} package(s) missing (${missing[*]}); run as root (e.g. sudo $0)" >&2
  exit 1
fi

echo "setup-debian12.sh: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup-debian12.sh: done"
