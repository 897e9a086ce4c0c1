#!/usr/bin/env bash
# Build, then run the test suite. Arguments go to ctest, e.g. scripts/test.sh -L unit
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
