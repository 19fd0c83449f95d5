#!/usr/bin/env bash
# Puts the current lavapipe on a Debian 12 machine: mesa-vulkan-drivers of the
# Mesa 25.0 series from bookworm-backports (1.5-2.4x faster than Debian 12's
# 22.3 on this renderer, same images), with the libdrm packages it needs, and
# nothing else from that suite. Called by tools/bootstrap.sh; docs/cli.md
# ("The Vulkan driver") says what it changes and how to opt out.
#
# - RAYTRACE_DEBIAN_MESA=1 keeps Debian's own Mesa (installing it if absent).
# - Not Debian 12, or no 25.0 offered: keeps (or installs) Debian's Mesa and says so.
# - Enables bookworm-backports if no apt source names it; backports' default
#   priority (100) means nothing else is ever taken from it unasked.
# - Pins mesa-vulkan-drivers to 25.0.* so that upgrades stay in the series.
# RAYTRACE_ETC (default /etc) is where os-release and apt's folders are read
# and written: the tests point it at a scratch tree.
set -euo pipefail
cd "$(dirname "$0")/.."

series=25.0
etc=${RAYTRACE_ETC:-/etc}
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
apt_get() { "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -q "$@"; }
installed() { dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true; }
keep_debian() {
  echo "install_mesa: $1; keeping Debian's Mesa"
  tools/install_packages.sh mesa-vulkan-drivers
  exit 0
}

[ "${RAYTRACE_DEBIAN_MESA:-0}" = 1 ] && keep_debian "RAYTRACE_DEBIAN_MESA=1"
codename=$(. "$etc/os-release" && echo "${VERSION_CODENAME:-}")
[ "$codename" = bookworm ] || keep_debian "not Debian 12 (bookworm) but '${codename:-unknown}'"
case "$(installed)" in "$series".*) exit 0 ;; esac

if ! grep -rqs -- "bookworm-backports" "$etc/apt/sources.list" "$etc/apt/sources.list.d/"; then
  echo "install_mesa: enabling bookworm-backports ($etc/apt/sources.list.d/bookworm-backports.sources)"
  printf '%s\n' "Types: deb" "URIs: http://deb.debian.org/debian" "Suites: bookworm-backports" "Components: main" \
    "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg" |
    "${as_root[@]}" tee "$etc/apt/sources.list.d/bookworm-backports.sources" >/dev/null
fi
printf '%s\n' "# tools/install_mesa.sh (raytrace): lavapipe stays in the Mesa $series series." \
  "Package: mesa-vulkan-drivers" "Pin: version $series.*" "Pin-Priority: 990" |
  "${as_root[@]}" tee "$etc/apt/preferences.d/raytrace-mesa" >/dev/null
apt_get update

version=$(apt-cache madison mesa-vulkan-drivers | awk -v s="$series." 'index($3, s) == 1 && $0 ~ /backports/ { print $3; exit }')
[ -n "$version" ] || keep_debian "bookworm-backports offers no Mesa $series"
echo "install_mesa: mesa-vulkan-drivers $version from bookworm-backports (was: $(installed || true))"
apt_get install -y --no-install-recommends "mesa-vulkan-drivers=$version" \
  libdrm2/bookworm-backports libdrm-amdgpu1/bookworm-backports libdrm-common/bookworm-backports
