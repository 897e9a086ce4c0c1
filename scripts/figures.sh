#!/usr/bin/env bash
# Builds saltus, runs the paper's impulse and pulse jumps and the impulse jump that flies
# (scenarios/impulse-flight.yaml) with figures, and copies the figures the README shows into
# docs/figures/.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/build.sh
build/saltus run scenarios/paper-impulse.yaml --out out/paper-impulse --plot
build/saltus run scenarios/paper-pulse.yaml --out out/paper-pulse --plot
build/saltus run scenarios/impulse-flight.yaml --out out/impulse-flight --plot

mkdir -p docs/figures
for f in stick_strip.png pitch_angles.png cog.png energy.png; do
  cp "out/impulse-flight/figures/$f" "docs/figures/$f"
done
cp out/paper-impulse/figures/contact_forces.png docs/figures/contact_forces.png
cp out/paper-pulse/figures/contact_forces.png docs/figures/pulse_contact_forces.png
echo "figures.sh: wrote docs/figures/"
