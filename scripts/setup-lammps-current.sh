#!/usr/bin/env bash
# A current LAMMPS beside Debian 12's: the 4 Feb 2025 release, from Debian 13's source package
# (apt alone: a private deb-src list for trixie, so the machine's own sources stay bookworm and no
# binary package of another suite is installed), built with LAMMPS's own CMake with MPI, GRANULAR
# and PLUGIN into .deps/lammps-4Feb2025/ (ignored by git). Run after scripts/setup-debian.sh (the
# compilers, MPI and CMake). A second run finds the install and returns at once.
#
# Prints the install prefix on its last line. The lmp and liblammps.so.0 there carry an RPATH to
# that prefix: the library has the same soname as Debian 12's liblammps0, and without it the 2025
# lmp would silently run the 2022 library (its banner would say 29 Sep 2021).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
deps="${WETLB_DEPS_DIR:-$here/.deps}"

debian_version=20250204+dfsg.1-2    # Debian 13's lammps source package
release=4Feb2025                     # the upstream release it packs (its tree's top folder)
prefix="$deps/lammps-$release"
install="$prefix/install"
stamp="$install/wetlb-build.version"
# what the tests need: MPI, atom style sphere (core), GRANULAR (the gran/hooke/history anchor),
# PLUGIN (plugin load wetlbplugin.so)
packages=(-D PKG_GRANULAR=on -D PKG_PLUGIN=on)
config="$debian_version ${packages[*]}"

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$config" ] && [ -x "$install/bin/lmp" ]; then
  echo "LAMMPS $release already built in $install" >&2
  echo "$install"
  exit 0
fi

# apt for trixie's sources only, in files of its own
apt_dir="$prefix/apt"
mkdir -p "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial"
mirror=$( (sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/*.sources 2>/dev/null || true) |
  awk '{print $1}' | grep -v security | grep -m 1 debian || true)
mirror=${mirror:-http://deb.debian.org/debian}
printf 'Types: deb-src\nURIs: %s\nSuites: trixie\nComponents: main\nSigned-By: %s\n' "$mirror" \
  /usr/share/keyrings/debian-archive-keyring.gpg >"$apt_dir/trixie-src.sources"
apt_opts=(-o "Dir::Etc::sourcelist=$apt_dir/trixie-src.sources" -o Dir::Etc::sourceparts=/dev/null
  -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::Cache=$apt_dir/cache")
apt-get "${apt_opts[@]}" update -qq

# the orig tarball's SHA-256 from the signed Sources index: the mirror may answer 404 for the .dsc
# (the one file apt would check it against) while the tarballs download
orig_sha=$(apt-cache "${apt_opts[@]}" showsrc lammps |
  awk -v want="$debian_version" '/^Package:/ {mine = 0} /^Version:/ {mine = ($2 == want)}
    /^[^ ]/ {on = 0} /^Checksums-Sha256:/ {on = mine; next}
    on && $3 ~ /orig\.tar/ {print $1, $3; exit}')
if [ -z "$orig_sha" ]; then
  echo "ERROR: Debian 13's Sources index has no lammps $debian_version" >&2
  exit 1
fi
orig_file=${orig_sha#* }
dl="$prefix/download"
mkdir -p "$dl"
if ! [ -f "$dl/$orig_file" ] || ! (cd "$dl" && echo "${orig_sha% *}  $orig_file" | sha256sum -c --quiet); then
  (cd "$dl" && apt-get "${apt_opts[@]}" source --download-only "lammps=$debian_version" \
    >/dev/null 2>&1 || true)
  (cd "$dl" && echo "${orig_sha% *}  $orig_file" | sha256sum -c --quiet) || {
    echo "ERROR: $orig_file did not download or does not match Debian's checksum" >&2
    exit 1
  }
fi

# the tree without what the build does not read (examples, tests, Fortran and Python modules)
src="$prefix/lammps-$release"
rm -rf "$src"
tar -xf "$dl/$orig_file" -C "$prefix" --exclude="lammps-$release/examples" \
  --exclude="lammps-$release/unittest" --exclude="lammps-$release/fortran"
build="$prefix/build"
rm -rf "$build" "$install"
cmake -S "$src/cmake" -B "$build" -D CMAKE_BUILD_TYPE=Release -D BUILD_MPI=on -D BUILD_OMP=off \
  -D BUILD_SHARED_LIBS=on -D LAMMPS_EXCEPTIONS=on "${packages[@]}" \
  -D CMAKE_INSTALL_PREFIX="$install" -D CMAKE_INSTALL_LIBDIR=lib \
  -D CMAKE_INSTALL_RPATH="$install/lib" >"$prefix/configure.log"
cmake --build "$build" -j "$(nproc)" --target install >"$prefix/build.log"
# the lmp just built must run this release's library, not Debian 12's (the same soname)
# (the help text is read whole: with pipefail, a reader that stops early sends lmp a SIGPIPE and
# fails the check at random)
banner=$("$install/bin/lmp" -h 2>/dev/null || true)
if [[ "$banner" != *"4 Feb 2025"* ]]; then
  echo "ERROR: $install/bin/lmp does not report LAMMPS 4 Feb 2025 (a library without RPATH?)" >&2
  exit 1
fi
echo "$config" >"$stamp"
echo "LAMMPS $release built in $install" >&2
echo "$install"
