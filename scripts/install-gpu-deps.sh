#!/usr/bin/env bash
# Installs the software GPU drivers that prism's wgpu oracle (src/gpu) runs on when a machine
# has no GPU, and nothing else; packages already present are left alone (idempotent).
#   mesa-vulkan-drivers  lavapipe, Mesa's CPU Vulkan driver (and its ICD json)   -> Backend::Vulkan
#   libvulkan1           the Vulkan loader wgpu dlopens (libvulkan.so.1)
#   libegl1              the EGL dispatch library wgpu dlopens (libEGL.so.1)    -> Backend::Gl
#   libegl-mesa0         Mesa's EGL vendor library (EGL_MESA_platform_surfaceless)
#   libgl1-mesa-dri      Mesa's DRI drivers, llvmpipe among them
# and the packages named on the command line (the test script adds `chromium`, the browser the
# HTML report's test loads the page in).
# Debian 12 / Ubuntu, as root (or with sudo). Usage: scripts/install-gpu-deps.sh [PACKAGE...]
set -euo pipefail

packages=(mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri "$@")

missing=()
for p in "${packages[@]}"; do
    if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
        echo "install-gpu-deps: $p is installed"
    else
        missing+=("$p")
    fi
done

if [ "${#missing[@]}" -eq 0 ]; then
    echo "install-gpu-deps: nothing to install"
    exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        sudo=(sudo)
    else
        echo "install-gpu-deps: need root (or sudo) to install: ${missing[*]}" >&2
        exit 1
    fi
fi

echo "install-gpu-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
echo "install-gpu-deps: done"
