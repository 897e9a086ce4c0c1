#!/usr/bin/env bash
# Build, then run the whole test suite in ./build; then the `unit`, `invariants` and `fuzz` tests
# under AddressSanitizer + UBSan in ./build-asan, which builds only what those run.
# Arguments go to both ctest runs, e.g. scripts/test.sh -R scenario
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"

# Clang, at -O0 without debug information: the sanitizers need no optimisation, and clang builds
# Eigen's templates in under half the time GCC takes (the release build above is GCC's, or the
# system compiler's).
# Warnings are errors in the release build above only: the sanitizers' instrumentation changes
# what a compiler's flow analysis reports (GCC 12: -Wmaybe-uninitialized inside libstdc++).
# Without the runtime dispatch: the release build above runs the clones this CPU picks, this one
# the code every x86-64 CPU runs. No examples and no Simbody cross-check: no test here runs them.
# The jump of two body counts, not eleven: the paper's 4 and the arms preset's and
# scenarios/custom-tree.yaml's 6 (a chain and a branched tree past the recursive dynamics'
# threshold, several AD passes); tree_jump_test's tests of other counts are skipped. The
# header-only core's heaviest suites are left to the release build (NO_SANITIZERS in
# tests/CMakeLists.txt).
labels=(unit invariants fuzz)
cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O0 -DNDEBUG" \
  -DSALTUS_SANITIZE=ON -DSALTUS_WERROR=OFF -DSALTUS_RUNTIME_DISPATCH=OFF \
  -DSALTUS_BODY_COUNTS="4;6" \
  -DSALTUS_BUILD_EXAMPLES=OFF -DCMAKE_DISABLE_FIND_PACKAGE_Simbody=ON
cmake --build build-asan -j"$(nproc)" --target "${labels[@]/#/tests_}"
ctest --test-dir build-asan --output-on-failure -j2 -L "^($(IFS='|'; echo "${labels[*]}"))\$" "$@"
