#!/usr/bin/env bash
# Install every missing Debian build/test dependency of saltus. Idempotent; silent if all present.
set -euo pipefail

PACKAGES="build-essential cmake libgtest-dev libbenchmark-dev libeigen3-dev libsundials-dev \
libyaml-cpp-dev gnuplot-nox libsimbody-dev valgrind clang-format clang"

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

missing=()
for pkg in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

SUDO=()
if [[ "$(id -u)" -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "setup.sh: missing packages (${missing[*]}) and not root / no sudo" >&2
    exit 1
  fi
fi

echo "setup.sh: installing missing packages: ${missing[*]}"
"${SUDO[@]}" apt-get update
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
