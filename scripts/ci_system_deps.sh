#!/usr/bin/env bash
# Debian packages that off-screen rendering (MUJOCO_GL=egl, Mesa's software EGL) needs.
# Installs them only when missing: `apt-get update` once, then one `apt-get install`.
# Needs root (or sudo) only when something is missing. Safe to run again.
set -euo pipefail
PACKAGES=(libegl1 libegl-mesa0 libgl1-mesa-dri)

missing=()
for pkg in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$pkg")
    fi
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "rendering system packages present: ${PACKAGES[*]}"
    exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
    echo "missing ${missing[*]} and no apt-get here: install Mesa's EGL by hand" >&2
    exit 1
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    SUDO="sudo"
fi
echo "installing ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
