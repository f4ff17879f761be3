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
  libzstd-dev zlib1g-dev libwebsocketpp-dev libasio-dev
  iproute2 nftables
  libssl-dev  # libcrypto: exg security makes keystores with it
  fastddsgen libfastrtps-dev  # Fast DDS 2.9: tests/interop checks another DDS reads and writes exgrasp's topics
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Test-only JavaScript: Foxglove's readers (tests/js/package-lock.json pins them),
# which the recording and bridge tests run with node. Reinstalled when the lock changes.
install_js() {
  local js
  js="$(dirname "$0")/../tests/js"
  if [ -f "$js/node_modules/.package-lock.json" ] && [ "$js/node_modules/.package-lock.json" -nt "$js/package-lock.json" ]; then
    return 0
  fi
  if ! command -v npm >/dev/null; then
    echo "install-deps: npm not found: the tests that check recordings with Foxglove's readers need Node 20 and npm" >&2
    exit 1
  fi
  echo "install-deps: installing Foxglove's readers for the tests (npm ci in tests/js)"
  (cd "$js" && npm ci --no-audit --no-fund --loglevel=error)
}

if [ ${#missing[@]} -eq 0 ]; then
  install_js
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
install_js
