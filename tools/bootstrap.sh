#!/usr/bin/env bash
# Installs the Debian 12 packages the build, the tests and the tools need
# (only those missing), the current lavapipe (Mesa 25.0 from bookworm-backports,
# see tools/install_mesa.sh; RAYTRACE_DEBIAN_MESA=1 keeps Debian's 22.3), then
# configures and builds into build/.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake ninja-build g++ pkg-config
  libvulkan-dev vulkan-validationlayers vulkan-tools glslang-tools spirv-tools
  libglm-dev libopenimageio-dev openimageio-tools nlohmann-json3-dev libcli11-dev
  libgtest-dev libtinyobjloader-dev libpng-dev libsimdjson-dev libassimp-dev
  python3 python3-matplotlib povray parallel
  libembree-dev
)
tools/install_packages.sh "${packages[@]}"
tools/install_mesa.sh

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
