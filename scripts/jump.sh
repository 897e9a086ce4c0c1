#!/usr/bin/env bash
# Build, then run the jump example.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/build.sh
if [[ ! -x build/examples/impulse_case2 ]]; then
  echo "jump.sh: build/examples/impulse_case2 was not built (examples/impulse_case2.cpp missing?)" >&2
  exit 1
fi
build/examples/impulse_case2 "$@"
