#!/usr/bin/env bash
# Installs those of the named Debian packages that are missing, as root or
# through sudo, without questions. The package lists are refreshed first: on a
# fresh machine they are empty or stale and `apt-get install` cannot find
# packages. Used by tools/bootstrap.sh and .ci/run.
set -euo pipefail

missing=()
for p in "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
((${#missing[@]})) || exit 0

# sudo resets the environment (env_reset), so DEBIAN_FRONTEND is set by env(1)
# inside it, where apt-get sees it.
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
echo "install_packages: installing ${missing[*]}"
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
