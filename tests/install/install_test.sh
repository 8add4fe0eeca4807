#!/usr/bin/env bash
# Configures aggfit without tests (no GoogleTest needed), installs the build tree BUILD into a scratch prefix and builds tests/install/consumer
# against it twice, as a user's project would: with find_package(aggfit) and with pkg-config.
# Both consumers run an indentation and read a measured file. The build's compiler and linker
# flags are passed on (a sanitizer build's libraries need the sanitizer runtime).
#   install_test.sh SOURCE_DIR BUILD_DIR "CXX_FLAGS" "EXE_LINKER_FLAGS"
set -euo pipefail
src=$1 build=$2 cxx_flags=${3:-} link_flags=${4:-}
scratch=$(mktemp -d "${TMPDIR:-/tmp}/aggfit_install_XXXXXX")
trap 'rm -rf "$scratch"' EXIT
prefix=$scratch/prefix
measured=$src/tests/data/indentation/hysitron_RobinSteel0000LC.txt

# 0. Without tests the build needs no test framework: it configures with GoogleTest hidden.
cmake -S "$src" -B "$scratch/no-tests" -G Ninja -DAGGFIT_BUILD_TESTS=OFF -DAGGFIT_BUILD_BENCH=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON >/dev/null

cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/aggfit lib/libaggfit_engine.a lib/libaggfit_calibrate.a \
         lib/cmake/aggfit/aggfitConfig.cmake lib/pkgconfig/aggfit.pc \
         include/aggfit/engine/protocol/indentation.hpp include/aggfit/calibrate/schema.hpp; do
  [ -e "$prefix/$f" ] || { echo "install_test: $f not installed" >&2; exit 1; }
done
"$prefix/bin/aggfit" --version

# 1. CMake: find_package(aggfit) from the prefix alone (no source tree on the include path).
cmake -S "$src/tests/install/consumer" -B "$scratch/cmake-build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" >/dev/null
cmake --build "$scratch/cmake-build" >/dev/null
"$scratch/cmake-build/consumer" "$measured"

# 2. pkg-config, by hand.
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
# shellcheck disable=SC2046,SC2086
c++ -O2 $cxx_flags $(pkg-config --cflags aggfit) "$src/tests/install/consumer/main.cpp" \
  -o "$scratch/pc-consumer" $link_flags $(pkg-config --libs aggfit)
"$scratch/pc-consumer" "$measured"
echo "install_test: the installed package builds and runs two consumers"
