#!/usr/bin/env bash
# Installs what the build needs (Debian 12) when it is missing, then
# configures and builds into $BUILD_DIR (default: build/).
#   DYNAPACK_CORE_ONLY=1  the codec and CLI alone: C++17, no VTK.
#   DYNAPACK_VTK_ONLY=1   the VTK modules against plain VTK (ParaView's
#                         bundled VTK on Debian), with Python wrapping.
#   DYNAPACK_FUZZ=1       the codec and CLI alone with clang, under ASan and
#                         UBSan (any finding fails), and the libFuzzer
#                         targets of Testing/Fuzz.
#   DYNAPACK_TSAN=1       the codec's tests alone under ThreadSanitizer, for
#                         the tests that decode on threads.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${BUILD_DIR:-$here/build}
fuzz=${DYNAPACK_FUZZ:-0}
tsan=${DYNAPACK_TSAN:-0}
core_only=${DYNAPACK_CORE_ONLY:-$fuzz}
if [ "$tsan" = 1 ]; then core_only=1; fi

packages=(cmake g++ make pkg-config xz-utils libgtest-dev libcli11-dev python3)
# clang, libFuzzer and the sanitizers' runtimes; llvm for llvm-symbolizer,
# which turns the reports' addresses into lines.
if [ "$fuzz" = 1 ]; then packages+=(clang libclang-rt-14-dev llvm); fi
if [ "$core_only" != 1 ]; then
  # ParaView 5.11's SDK and what its CMake config asks for.
  packages+=(paraview-dev paraview python3-paraview libdouble-conversion-dev
             libutfcpp-dev liblz4-dev mpi-default-dev xvfb xauth x11-utils python3-numpy)
  # The benchmark's peers.
  packages+=(libdraco-dev libmeshoptimizer-dev libfpzip-dev libzfp-dev libzstd-dev
             liblzma-dev python3-matplotlib)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

options=(-DCMAKE_BUILD_TYPE=Release -DDYNAPACK_BUILD_TESTS=ON -DDYNAPACK_BUILD_FUZZERS=OFF -DDYNAPACK_SANITIZERS=)
if [ "$fuzz" = 1 ]; then
  # -O2 -g: fast enough to fuzz, and the reports name the lines.
  options=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DDYNAPACK_BUILD_TESTS=ON -DDYNAPACK_BUILD_FUZZERS=ON
           -DDYNAPACK_SANITIZERS=address,undefined -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
elif [ "$tsan" = 1 ]; then
  options=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DDYNAPACK_BUILD_TESTS=ON -DDYNAPACK_BUILD_FUZZERS=OFF
           -DDYNAPACK_SANITIZERS=thread)
fi
# Every option given explicitly, so a build folder reused for another
# variant does not keep the last one's from its cache.
if [ "$core_only" = 1 ]; then
  options+=(-DDYNAPACK_WITH_PARAVIEW=OFF -DDYNAPACK_WITH_VTK=OFF -DDYNAPACK_BUILD_BENCH=OFF)
elif [ "${DYNAPACK_VTK_ONLY:-0}" = 1 ]; then
  options+=(-DDYNAPACK_WITH_PARAVIEW=OFF -DDYNAPACK_WITH_VTK=ON -DDYNAPACK_BUILD_BENCH=OFF)
else
  options+=(-DDYNAPACK_WITH_PARAVIEW=ON -DDYNAPACK_WITH_VTK=OFF -DDYNAPACK_BUILD_BENCH=ON)
fi
cmake -S "$here" -B "$build_dir" "${options[@]}" > "$build_dir.configure.log" 2>&1 ||
  { cat "$build_dir.configure.log"; exit 1; }
if [ "$tsan" = 1 ]; then
  cmake --build "$build_dir" -j"$(nproc)" --target dynapack_core_tests
else
  cmake --build "$build_dir" -j"$(nproc)"
fi
