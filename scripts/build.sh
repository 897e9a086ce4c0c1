#!/usr/bin/env bash
# Configure and build saltus into ./build (Release, -Werror).
# Extra configure arguments: SALTUS_CMAKE_ARGS="-DSALTUS_SANITIZE=ON ..." scripts/build.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/setup.sh

# shellcheck disable=SC2206  # word splitting of SALTUS_CMAKE_ARGS is intended
extra_args=(${SALTUS_CMAKE_ARGS:-})
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSALTUS_WERROR=ON "${extra_args[@]}"
cmake --build build -j"$(nproc)"
