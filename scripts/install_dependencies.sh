#!/usr/bin/env bash
# Installs the Debian 12 packages stillslam builds and runs with (root or sudo). curl is for
# download_models.sh and download_datasets.sh: a minimal Debian 12 has neither curl nor wget, and
# without one the demo could never fetch the detector models.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache lld pkg-config git curl ca-certificates
  libopencv-dev libopencv-contrib-dev
  libeigen3-dev libceres-dev
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libtbb-dev
  python3 python3-numpy python3-opencv python3-onnx
  libcpp-httplib-dev libjs-three chromium liboctomap-dev
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all ${#packages[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install_dependencies: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install_dependencies: installing ${missing[*]}"
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
