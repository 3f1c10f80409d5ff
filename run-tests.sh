#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds everything (codec,
# CLI, benchmarks, VTK modules, ParaView plugin) and runs ctest; then builds
# the VTK modules against plain VTK, and the codec and CLI alone without VTK,
# and runs their tests too; then the codec and CLI with clang under ASan and
# UBSan: each fuzz target for a minute (DYNAPACK_FUZZ_SECONDS), then the tests;
# last, the tests that decode on threads under ThreadSanitizer.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
full=${BUILD_DIR:-$here/build}
BUILD_DIR=$full "$here/Tools/setup.sh"
(cd "$full" && ctest --output-on-failure -j2)
BUILD_DIR=$full-vtk DYNAPACK_VTK_ONLY=1 "$here/Tools/setup.sh"
(cd "$full-vtk" && ctest --output-on-failure -j2)
BUILD_DIR=$full-core DYNAPACK_CORE_ONLY=1 "$here/Tools/setup.sh"
(cd "$full-core" && ctest --output-on-failure -j2)
BUILD_DIR=$full-fuzz DYNAPACK_FUZZ=1 "$here/Tools/setup.sh"
export UBSAN_OPTIONS=print_stacktrace=1
"$here/Testing/Fuzz/run_fuzzers.sh" "$full-fuzz" "${DYNAPACK_FUZZ_SECONDS:-60}"
(cd "$full-fuzz" && ctest --output-on-failure -j2)
BUILD_DIR=$full-tsan DYNAPACK_TSAN=1 "$here/Tools/setup.sh"
# Any race reported fails the test (halt_on_error: at once).
(cd "$full-tsan" && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure -j2 \
  -R '^(FrameParts\.(AnyThreadCountGivesTheSameValues|ATaskThatThrowsReachesTheCaller)|Pieces\.ThreadsChangeNoByte|Pieces\.WholeFileDecodesAsTheOnePieceFile)$')
