#!/usr/bin/env bash
# Installs everything Kestrel's build, tests and cross builds need, from Debian 12's packages.
# Idempotent: when every package is present it changes nothing and needs no network.
set -euo pipefail

host_packages=(
  build-essential cmake ninja-build pkg-config ccache git file
  libeigen3-dev libccd-dev libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev
  libmbedtls-dev zlib1g-dev libapriltag-dev clang-format-14 clang-14 libclang-rt-14-dev valgrind jq
  qemu-user crossbuild-essential-arm64 crossbuild-essential-armhf
  python3 python3-numpy python3-cvxopt r-cran-quadprog
)
# Every library a cross build links, for each target architecture.
# libapriltag-dev cannot be installed for two architectures (its CMake files clash); cross builds
# link the runtime library and use the host package's headers (same version).
cross_libraries=(libccd-dev libgtest-dev libbenchmark-dev libmbedtls-dev zlib1g-dev libapriltag3)
cross_arches=(arm64 armhf)

missing=()
for pkg in "${host_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
# Node.js with npm (the machines come with Node 20; Debian's own packages otherwise).
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
for arch in "${cross_arches[@]}"; do
  for lib in "${cross_libraries[@]}"; do
    dpkg-query -W -f='${Status}' "$lib:$arch" 2>/dev/null | grep -q "install ok installed" \
      || missing+=("$lib:$arch")
  done
done

# The MAVLink interoperability tests run node-mavlink, pinned by tests/interop/package-lock.json.
install_node_modules() {
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/interop"
  if [[ ! -d "$dir/node_modules/node-mavlink" ]] || [[ "$dir/package-lock.json" -nt "$dir/node_modules" ]]; then
    echo "setup: npm ci in tests/interop"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all packages present"
  install_node_modules
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=sudo
  else
    echo "setup: need root (or sudo) to run apt-get for: ${missing[*]}" >&2
    exit 1
  fi
else
  SUDO=
fi
for arch in "${cross_arches[@]}"; do
  dpkg --print-foreign-architectures | grep -qx "$arch" || $SUDO dpkg --add-architecture "$arch"
done
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
# --no-remove: a foreign-architecture -dev package must never push out a host package.
$SUDO apt-get install -y -q --no-install-recommends --no-remove "${missing[@]}"
install_node_modules
echo "setup: done"
