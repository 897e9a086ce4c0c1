#!/usr/bin/env bash
# Builds saltus, runs the paper's impulse and pulse jumps, the impulse jump that flies
# (scenarios/impulse-flight.yaml) and the jump that lands and stands (scenarios/jump-and-land.yaml)
# with figures, draws the compliant landing's convergence to the rigid one, and copies the
# figures the README shows into docs/figures/.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/build.sh
build/saltus run scenarios/paper-impulse.yaml --out out/paper-impulse --plot
build/saltus run scenarios/paper-pulse.yaml --out out/paper-pulse --plot
build/saltus run scenarios/impulse-flight.yaml --out out/impulse-flight --plot
build/saltus run scenarios/jump-and-land.yaml --out out/jump-and-land --plot

mkdir -p docs/figures
for f in stick_strip.png pitch_angles.png cog.png energy.png; do
  cp "out/impulse-flight/figures/$f" "docs/figures/$f"
done
cp out/paper-impulse/figures/contact_forces.png docs/figures/contact_forces.png
cp out/paper-pulse/figures/contact_forces.png docs/figures/pulse_contact_forces.png
cp out/jump-and-land/figures/stick_strip.png docs/figures/landing_strip.png
cp out/jump-and-land/figures/contact_forces.png docs/figures/landing_contact_forces.png

# The compliant landing's convergence to the rigid one as the ground stiffens.
mkdir -p out/ground-convergence
build/examples/ground_convergence scenarios/jump-and-land-compliant.yaml \
  > out/ground-convergence/convergence.csv
gnuplot <<'GP'
set terminal pngcairo size 900,420 font "sans,10"
set output "docs/figures/ground_convergence.png"
set datafile separator ","
set key autotitle columnhead top right
set multiplot layout 1,2 title "Compliant landing against the rigid one (scenarios/jump-and-land-compliant.yaml)"
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xlabel "ground stiffness k (N/m^{1.5}), dissipation 2 (k/10^6)^{1/2} s/m"
set ylabel "difference"
set grid
plot "out/ground-convergence/convergence.csv" using 1:3 with linespoints pt 7 title "CoG state (m, m/s), 0.05-0.3 s after touchdown", \
     "" using 1:4 with linespoints pt 5 title "lowest CoG (m)", \
     "" using 1:(abs($5/$6-1)) with linespoints pt 9 title "peak force after the impact (relative)"
unset logscale y
set format y "%g"
set ylabel "peak vertical force (body weights)"
set logscale y
set format y "10^{%L}"
plot "out/ground-convergence/convergence.csv" using 1:($7/$8) with linespoints pt 7 title "compliant: the impact's peak", \
     "" using 1:($5/$8) with linespoints pt 5 title "compliant: after the impact (20 ms on)", \
     "" using 1:($6/$8) with lines dt 2 lw 2 title "rigid: after the impact"
unset multiplot
GP
echo "figures.sh: wrote docs/figures/"
