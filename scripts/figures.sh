#!/usr/bin/env bash
# Builds saltus, runs the paper's impulse and pulse jumps with figures, and copies the figures the
# README shows into docs/figures/.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/build.sh
build/saltus run scenarios/paper-impulse.yaml --out out/paper-impulse --plot
build/saltus run scenarios/paper-pulse.yaml --out out/paper-pulse --plot

mkdir -p docs/figures
for f in stick_strip.png contact_forces.png pitch_angles.png cog.png energy.png; do
  cp "out/paper-impulse/figures/$f" "docs/figures/$f"
done
cp out/paper-pulse/figures/contact_forces.png docs/figures/pulse_contact_forces.png
echo "figures.sh: wrote docs/figures/"
