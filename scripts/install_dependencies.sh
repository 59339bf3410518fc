#!/usr/bin/env bash
# Installs every Debian package that wavestrike's build, tests, benchmarks and plots need (Debian 12, as
# root). Idempotent: packages already present are left as they are.
#
#   scripts/install_dependencies.sh [--calculix [DIR]]
#
# --calculix also fetches the source of Debian's CalculiX package (calculix-ccx 2.20) into DIR (default
# /opt/wavestrike/third_party; never the repository) with its build dependencies, for the `calculix`
# structure back end (adapters/calculix/README.md): a deb-src entry is made from the machine's own Debian
# source list (/etc/apt/sources.list.d/debian.sources, the same mirrors and suites), then
# `apt-get build-dep calculix-ccx` and `apt-get source calculix-ccx`. CMake finds the source there
# (WAVESTRIKE_CCX_SOURCE_DIR) and builds wavestrike-ccx from it with the project's patch.
set -euo pipefail
with_calculix=0
calculix_dir=/opt/wavestrike/third_party
while [ $# -gt 0 ]; do
  case "$1" in
    --calculix)
      with_calculix=1
      if [ $# -gt 1 ] && [ "${2#--}" = "$2" ]; then calculix_dir=$2; shift; fi
      ;;
    *) echo "install_dependencies: unknown option $1 (allowed: --calculix [DIR])" >&2; exit 2 ;;
  esac
  shift
done

install_calculix_source() {
  local list=/etc/apt/sources.list.d/debian.sources src=/etc/apt/sources.list.d/wavestrike-debian-src.sources
  if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
    if [ ! -f "$list" ]; then
      echo "install_dependencies: no $list to make a deb-src entry from; add one for bookworm by hand" >&2
      exit 1
    fi
    # The same mirrors, suites and keys as the binary entries, for source packages.
    sed -e 's/^Types:.*/Types: deb-src/' "$list" > "$src"
    echo "install_dependencies: made $src from $list"
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get build-dep -y -qq calculix-ccx
  apt-get install -y -qq --no-install-recommends dpkg-dev gfortran
  mkdir -p "$calculix_dir"
  if ! ls -d "$calculix_dir"/calculix-ccx-2.20* >/dev/null 2>&1; then
    (cd "$calculix_dir" && apt-get source -qq calculix-ccx=2.20-1)
  fi
  echo "install_dependencies: CalculiX source in $(ls -d "$calculix_dir"/calculix-ccx-2.20* | head -1)" \
       "(configure with -DWAVESTRIKE_CCX_SOURCE_DIR=... if not the default)"
}
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libhdf5-dev libyaml-cpp-dev libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libspdlog-dev
  python3-matplotlib python3-numpy python3-scipy python3-h5py python3-yaml
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all ${#packages[@]} packages present"
  if [ $with_calculix -eq 1 ]; then
    [ "$(id -u)" -eq 0 ] || { echo "install_dependencies: --calculix needs root" >&2; exit 1; }
    install_calculix_source
  fi
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install_dependencies: run as root (or with sudo) to install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_dependencies: installed ${missing[*]}"
[ $with_calculix -eq 0 ] || install_calculix_source
