#!/usr/bin/env bash
# tools/unpack_mesa.sh SERIES DIR: unpacks (never installs) the newest
# mesa-vulkan-drivers of SERIES (e.g. 22.3 or 25.0) that apt offers into DIR and
# prints the path of an ICD manifest for it, to select with VK_ICD_FILENAMES.
# CI runs the device tests on the driver tools/install_mesa.sh did not install
# this way (.ci/run). Exits 3 when no such version is offered.
set -euo pipefail
series=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)
version=$(apt-cache madison mesa-vulkan-drivers | awk -v s="$series." 'index($3, s) == 1 { print $3; exit }')
if [ -z "$version" ]; then
  echo "unpack_mesa: no mesa-vulkan-drivers $series.* offered" >&2
  exit 3
fi
if [ ! -f "$dir/version" ] || [ "$(cat "$dir/version")" != "$version" ]; then
  rm -rf "$dir/root" "$dir"/*.deb
  # apt-get download as root warns that its sandbox user cannot write here; harmless.
  (cd "$dir" && apt-get download -qq "mesa-vulkan-drivers=$version" 2>&1 | grep -v "unsandboxed" >&2 || true)
  dpkg-deb -x "$dir"/mesa-vulkan-drivers_*.deb "$dir/root"
  echo "$version" >"$dir/version"
fi
lib=$(find "$dir/root" -name libvulkan_lvp.so | head -n 1)
[ -n "$lib" ] || { echo "unpack_mesa: no libvulkan_lvp.so in mesa-vulkan-drivers $version" >&2; exit 1; }
printf '{"file_format_version": "1.0.0", "ICD": {"library_path": "%s", "api_version": "1.3.0"}}\n' "$lib" \
  >"$dir/lvp_icd.json"
echo "$dir/lvp_icd.json"
