#!/usr/bin/env bash
# Installs every Debian package stereoguide needs to build, test, benchmark and run its demo.
# Idempotent: when everything is present it does nothing; otherwise one apt-get update, one install.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  clang-format         # make format-check (CI): one layout for every C++ file
  libopencv-dev        # image processing, calibration primitives, homographies, stereo baselines
  libeigen3-dev        # linear algebra
  libcli11-dev         # command line
  nlohmann-json3-dev   # JSON output and inputs
  libyaml-cpp-dev      # plain YAML rig files: ROS camera_info pairs, Kalibr camchains
  libgtest-dev libgmock-dev  # unit and accuracy tests
  libbenchmark-dev     # make bench
  chromium             # browser test of the demo report
  clang-14 libfuzzer-14-dev libclang-rt-14-dev  # make fuzz: libFuzzer targets (ASan + UBSan with them)
  pybind11-dev python3-pybind11 python3-dev  # the Python module stereoguide (python/)
  python3-numpy python3-pytest python3-opencv  # its arrays, its pytest suite (cv2 reads the test images)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "install-deps: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
