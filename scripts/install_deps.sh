#!/usr/bin/env bash
# Installs the Debian packages pcl_greenseg builds and tests with. Skips apt-get entirely
# when everything is already there.
set -euo pipefail
packages=(cmake make g++ pkg-config libpcl-dev libeigen3-dev libflann-dev libboost-dev
          libyaml-cpp-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
          libpng-dev libtiff-dev
          liblz4-dev libbz2-dev
          pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "installing: ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
