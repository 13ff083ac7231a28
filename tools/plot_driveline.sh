#!/usr/bin/env bash
# Makes docs/img/driveline_order2.png: the 2nd-order torque at the gearbox
# input (the clutch damper's) over engine speed in the run-up of
# vehicles/driveline_runup.yaml, with the centrifugal pendulum absorber and
# with its pendulums locked, from the acceptance test
# tests/sim/driveline_test.c (it writes the curves when
# SIDCAR_DRIVELINE_DATA is set).
# Usage: tools/plot_driveline.sh [build-dir [output.png]]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
png="${2:-$root/docs/img/driveline_order2.png}"
test_exe="$build/tests/sim/driveline_test"
if [[ ! -x "$test_exe" ]]; then
  cmake -S "$root" -B "$build" >/dev/null
  cmake --build "$build" -j2 --target driveline_test >/dev/null
fi
command -v gnuplot >/dev/null || { echo "gnuplot is not installed" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
SIDCAR_DRIVELINE_DATA="$tmp" "$test_exe" test_absorber_takes_out_order_2 >/dev/null
gnuplot <<GP
set terminal pngcairo size 1200,900 font 'sans,11'
set output '$png'
set multiplot layout 2,1 title "driveline.urdf run-up (1st gear, 40 N m, 12% downhill): order 2 of a 4-cylinder"
set grid
set key outside right top
set xrange [900:4200]
set logscale y
set xlabel 'engine speed [rpm]'
set ylabel 'order-2 torque at the gearbox input [N m]'
plot '$tmp/driveline_order2.dat' using 1:2 with lines lw 2 lc rgb '#d62728' title 'pendulums locked', \
     '' using 1:3 with lines lw 2 lc rgb '#1f77b4' title 'absorber tuned to order 2'
set ylabel 'locked / absorber'
plot '$tmp/driveline_order2.dat' using 1:(\$2/\$3) with lines lw 2 lc rgb '#1f77b4' title 'gearbox input (clutch-damper torque)', \
     '' using 1:(\$5/\$6) with lines lw 1.5 lc rgb '#2ca02c' title 'flywheel speed', \
     '' using 1:4 with lines dt 2 lw 1.5 lc rgb '#000000' title 'linear theory (flywheel)', \
     '' using 1:(sqrt(\$4)) with lines dt 3 lw 1.5 lc rgb '#555555' title 'sqrt of it: the bound tested'
unset multiplot
GP
echo "wrote $png"
