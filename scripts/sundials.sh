#!/usr/bin/env bash
# CVODE compiled with the project's optimization, from Debian's own source package of the
# SUNDIALS that Debian 12 ships (docs/design.md, "Build": Debian's libsundials is built at
# -O0, and its step and error control were a tenth of a run's instructions).
#   bash scripts/sundials.sh PREFIX
# builds and installs CVODE's static libraries into PREFIX (once per Debian version: the
# stamp PREFIX/tiltops-sundials.stamp, written last, names the source package) and prints
# PREFIX's CMake package directory. It prints nothing, and says why on stderr, when the
# source package cannot be had (neither apt's deb-src entries nor its archives' source
# indices reach it): the build then links Debian's libsundials. The same version and source
# as Debian's library: run folders compared byte for byte.
set -euo pipefail
prefix=$(realpath -m "$1")
config_dir="$prefix/lib/cmake/sundials"
stamp="$prefix/tiltops-sundials.stamp"
# The source package and version that libsundials-dev was built from (a binNMU's binary
# version has no source of its own).
source=$(dpkg-query -W -f='${source:Package}=${source:Version}' libsundials-dev 2>/dev/null || true)
if [ -z "$source" ] || [ "$source" = "=" ]; then
  echo "sundials.sh: libsundials-dev is not installed; using whatever SUNDIALS CMake finds" >&2
  exit 0
fi
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$source" ] && [ -f "$config_dir/SUNDIALSConfig.cmake" ]; then
  echo "$config_dir"
  exit 0
fi
# Not built, built from another version, or an install that was interrupted (no stamp).
rm -rf "$prefix"
work="$prefix-src"
rm -rf "$work"
mkdir -p "$work"
# `apt-get source` unpacks with Debian's patches applied (dpkg-source, from dpkg-dev).
# Debian 12 as installed has no deb-src entry. Then the same archives' source indices are
# fetched into a private apt state under $work (apt's own sources turned from deb into
# deb-src; the machine's apt configuration and lists are not touched).
private_apt() {
  local parts="$work/apt/sources.list.d" f
  mkdir -p "$parts" "$work/apt/lists/partial" "$work/apt/cache/archives/partial"
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] && sed 's/^Types:.*/Types: deb-src/' "$f" >"$parts/$(basename "$f")"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] && sed -n 's/^[[:space:]]*deb[[:space:]]/deb-src /p' "$f" >"$parts/$(basename "$f" .list).list"
  done
  apt_options=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$parts"
               -o Dir::State::Lists="$work/apt/lists" -o Dir::Cache="$work/apt/cache"
               -o APT::Sandbox::User=root)
  # A third-party archive without source indices makes update fail as a whole; what counts
  # is whether Debian's own indices came, which `apt-get source` then tells.
  apt-get "${apt_options[@]}" update -qq ||
    echo "sundials.sh: apt-get update of the source indices reported errors (above); trying the source anyway"
}
apt_options=()
if ! (cd "$work" && apt-get source -qq "$source" >"$work/apt.log" 2>&1) &&
   ! { private_apt >>"$work/apt.log" 2>&1 &&
       (cd "$work" && apt-get "${apt_options[@]}" source -qq "$source" >>"$work/apt.log" 2>&1); }; then
  echo "sundials.sh: Debian's source package $source is not available (neither from apt's" \
       "deb-src entries nor from its archives' source indices; see $work/apt.log):" \
       "linking Debian's libsundials (built at -O0) instead" >&2
  exit 0
fi
src=$(find "$work" -mindepth 1 -maxdepth 1 -type d -name 'sundials-*' | head -n 1)
if [ -z "$src" ]; then
  echo "sundials.sh: the source package unpacked nothing; linking Debian's libsundials" >&2
  exit 0
fi
# CVODE (with its fixed-point solver) and the serial vector are what tiltops links; SUNDIALS
# 6.4.1 also always builds its small matrix and solver modules. Position-independent: the
# project's executables are PIE, as Debian's g++ makes them. No contraction of a·b + c into
# fused multiply-adds (GCC contracts by default where the target has FMA), so that the
# optimized library computes what Debian's does, operation for operation.
if ! { cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
          -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG -ffp-contract=off" \
          -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON \
          -DBUILD_ARKODE=OFF -DBUILD_CVODE=ON -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF \
          -DBUILD_KINSOL=OFF -DBUILD_NVECTOR_MANYVECTOR=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF \
          -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_INSTALL=OFF \
          -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib &&
        cmake --build "$work/build" -j"$(nproc 2>/dev/null || echo 2)" &&
        cmake --install "$work/build"; } >"$work/build.log" 2>&1; then
  echo "sundials.sh: building CVODE from Debian's source failed (see $work/build.log);" \
       "linking Debian's libsundials instead" >&2
  rm -rf "$prefix"
  exit 0
fi
rm -rf "$work/build"
echo "$source" >"$stamp"  # last: a stamp means a whole install
echo "$config_dir"
