#!/usr/bin/env bash
# CVODE compiled with the project's optimization, from Debian's own source package of the
# SUNDIALS that Debian 12 ships (docs/design.md, "Build": Debian's libsundials is built at
# -O0, and its step and error control were a tenth of a run's instructions).
#   bash scripts/sundials.sh PREFIX
# builds and installs CVODE's static libraries into PREFIX (once) and prints PREFIX's CMake
# package directory; it prints nothing, and says why on stderr, when the source package
# cannot be had (no deb-src entry for apt): the build then links Debian's libsundials.
# The same version and source as Debian's library: run folders compared byte for byte.
set -euo pipefail
prefix=$(realpath -m "$1")
config="$prefix/lib/cmake/sundials/SUNDIALSConfig.cmake"
if [ -f "$config" ]; then
  dirname "$config"
  exit 0
fi
version=$(dpkg-query -W -f='${Version}' libsundials-dev 2>/dev/null || true)
if [ -z "$version" ]; then
  echo "sundials.sh: libsundials-dev is not installed; using whatever SUNDIALS CMake finds" >&2
  exit 0
fi
work="$prefix-src"
rm -rf "$work"
mkdir -p "$work"
# `apt-get source` unpacks with Debian's patches applied (dpkg-source, from dpkg-dev).
if ! (cd "$work" && apt-get source -qq "sundials=$version" >"$work/apt.log" 2>&1); then
  echo "sundials.sh: Debian's source of sundials $version is not available (apt needs a deb-src entry;" \
       "see $work/apt.log): linking Debian's libsundials (built at -O0) instead" >&2
  exit 0
fi
src=$(find "$work" -mindepth 1 -maxdepth 1 -type d -name 'sundials-*' | head -n 1)
if [ -z "$src" ]; then
  echo "sundials.sh: the source package unpacked nothing; linking Debian's libsundials" >&2
  exit 0
fi
# Only what tiltops links: CVODE (with its fixed-point solver) and the serial vector.
# Position-independent: the project's executables are PIE, as Debian's g++ makes them.
if ! { cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
          -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
          -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON \
          -DBUILD_ARKODE=OFF -DBUILD_CVODE=ON -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF \
          -DBUILD_KINSOL=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DEXAMPLES_ENABLE_C=OFF \
          -DEXAMPLES_INSTALL=OFF -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib &&
        cmake --build "$work/build" -j"$(nproc 2>/dev/null || echo 2)" &&
        cmake --install "$work/build"; } >"$work/build.log" 2>&1; then
  echo "sundials.sh: building CVODE from Debian's source failed (see $work/build.log);" \
       "linking Debian's libsundials instead" >&2
  rm -rf "$prefix"
  exit 0
fi
rm -rf "$work/build"
dirname "$config"
