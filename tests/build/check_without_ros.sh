#!/usr/bin/env bash
# @brief Configures pomeseg with POMESEG_WITH_ROS=OFF in a scratch folder and checks that nothing it would build or
# link mentions ROS (the programs keep building where ROS is missing). Usage: check_without_ros.sh SOURCE_DIR
set -euo pipefail
source_dir=$1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
if ! cmake -S "$source_dir" -B "$scratch" -G Ninja -DPOMESEG_WITH_ROS=OFF -DPOMESEG_BUILD_TESTS=OFF \
     -DPOMESEG_BUILD_BENCHMARKS=OFF -DPOMESEG_BUILD_GUI=OFF >"$scratch/configure.log" 2>&1; then
  echo "configure with POMESEG_WITH_ROS=OFF failed:"; tail -20 "$scratch/configure.log"; exit 1
fi
# The commands ninja would run for the programs: no ROS include, library or target.
commands=$(ninja -C "$scratch" -t commands pomeseg-cli pomeseg-armd)
if grep -E -q 'roscpp|actionlib|rosbridge|ros_client|/usr/include/ros|roslz4' <<<"$commands"; then
  echo "a build without ROS still uses ROS:"; grep -E -m5 'roscpp|actionlib|rosbridge|ros_client|roslz4' <<<"$commands"; exit 1
fi
for target in pomeseg-cli pomeseg-armd; do
  ninja -C "$scratch" -t query "$target" >/dev/null || { echo "no target $target without ROS"; exit 1; }
done
echo "without ROS: pomeseg-cli and pomeseg-armd configure and link no ROS"
