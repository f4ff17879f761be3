#!/usr/bin/env bash
# Installs the Debian 12 packages exgrasp needs, if any are missing. Works as root
# or through sudo; does nothing (and needs no network) when all are present.
set -euo pipefail

PACKAGES=(
  build-essential cmake ccache pkg-config python3
  cyclonedds-dev cyclonedds-tools
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  libgtest-dev
  libmujoco-dev libosmesa6-dev libeigen3-dev libpcl-dev libpng-dev
  libompl-dev libfcl-dev liboctomap-dev
  libbenchmark-dev iceoryx
  clang libclang-rt-14-dev
  libtorch-dev libopenblas0-pthread gnuplot-nox
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then
    SUDO="sudo"
  else
    echo "install-deps: missing packages (${missing[*]}) and not root, and sudo is not available" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
