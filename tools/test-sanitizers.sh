#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-asan/ and runs it (CI runs this after the Release tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
flags="-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# peel-mpi is left out here: LeakSanitizer reports Open MPI's own allocations
# (MPI_Init keeps them to the end); the MPI tests run in the Release suite.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DPEEL_BUILD_BENCH=OFF -DPEEL_WITH_PYTHON=OFF -DPEEL_WITH_MPI=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > build-asan.log 2>&1 \
  || { cat build-asan.log; exit 1; }
cmake --build build-asan -j"$(nproc)" >> build-asan.log 2>&1 || { tail -50 build-asan.log; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
