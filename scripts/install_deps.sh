#!/usr/bin/env bash
# Installs every Debian 12 package that vilog's build and tests need.
# Idempotent, non-interactive; run as root (or through sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libceres-dev libpcl-dev libopencv-dev libyaml-cpp-dev
  libboost-dev libboost-filesystem-dev libboost-math-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libgeographiclib-dev libcli11-dev libspdlog-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
