#!/usr/bin/env bash
# Install WETLB's build dependencies on Debian 12 and fetch the LAMMPS source package that matches the
# installed liblammps0 (Debian's liblammps-dev lacks headers every style needs, e.g. fmt/ and
# neigh_request.h). The source is unpacked under .deps/ (ignored by git); nothing of LAMMPS is committed.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
deps="${WETLB_DEPS_DIR:-$here/.deps}"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive

# liggghts, libliggghts-dev: build/liggghts, the collision styles on Debian's LIGGGHTS 3.8.0
packages=(lammps liblammps-dev liggghts libliggghts-dev libopenmpi-dev openmpi-bin libeigen3-dev
  libgtest-dev cmake g++ make dpkg-dev pkg-config libfftw3-dev libfftw3-mpi-dev python3-numpy python3-matplotlib
  python3-vtk9)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# deb-src entry for bookworm main on the mirror the machine already uses
srcfile=/etc/apt/sources.list.d/wetlb-deb-src.sources
need_update=0
if [ ! -f "$srcfile" ]; then
  mirror=$( (sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/*.sources 2>/dev/null || true) |
    awk '{print $1}' | grep -v security | grep -m 1 debian || true)
  mirror=${mirror:-http://deb.debian.org/debian}
  printf 'Types: deb-src\nURIs: %s\nSuites: bookworm\nComponents: main\nSigned-By: %s\n' "$mirror" \
    /usr/share/keyrings/debian-archive-keyring.gpg | $SUDO tee "$srcfile" >/dev/null
  need_update=1
fi
if [ ${#missing[@]} -gt 0 ] || [ "$need_update" -eq 1 ]; then
  $SUDO apt-get update -qq
fi
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# LAMMPS source matching the installed library
# source version of the installed binary (a binNMU such as +b2 rebuilds the same source)
lib_version=$(dpkg-query -W -f='${source:Version}' liblammps0)
stamp="$deps/lammps-src.version"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$lib_version" ] && [ -d "$deps/lammps-src/src" ]; then
  echo "LAMMPS source $lib_version already in $deps/lammps-src"
  exit 0
fi
mkdir -p "$deps"
tmp=$(mktemp -d "$deps/dl.XXXXXX")
(cd "$tmp" && apt-get source --download-only "lammps=$lib_version" >/dev/null)
dsc=$(ls "$tmp"/lammps_*.dsc)
src_version=$(sed -n 's/^Version: //p' "$dsc")
if [ "$src_version" != "$lib_version" ]; then
  echo "ERROR: LAMMPS source package $src_version does not match installed liblammps0 $lib_version" >&2
  exit 1
fi
orig=$(ls "$tmp"/lammps_*.orig.tar.* | head -n 1)
rm -rf "$deps/lammps-src"
mkdir -p "$deps/lammps-src"
tar -xf "$orig" -C "$deps/lammps-src" --strip-components=1
rm -rf "$tmp"
echo "$lib_version" >"$stamp"
echo "LAMMPS source $lib_version unpacked in $deps/lammps-src"
