#!/usr/bin/env bash
# Installs what is missing, builds, and runs the paper's impulse jump (section 4.1): writes
# out/paper-impulse/{trajectory.csv,summary.json} and its figures, and prints the results beside
# the paper's.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
scripts/build.sh
build/saltus run scenarios/paper-impulse.yaml --out out/paper-impulse --paper --plot
