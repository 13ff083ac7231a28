#!/usr/bin/env bash
# Makes docs/img/driveline_order2.png: the 2nd-order torque at the gearbox
# input (the clutch damper's) at engine speeds held from 1200 to 4000 rpm
# (40 N m, 1st gear), with the centrifugal pendulum absorber and with its
# pendulums locked, measured and estimated, from the acceptance test
# tests/sim/driveline_test.c (it writes them when SIDCAR_DRIVELINE_DATA is
# set).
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
SIDCAR_DRIVELINE_DATA="$tmp" "$test_exe" test_absorber_order2_speed_by_speed >/dev/null
gnuplot <<GP
set terminal pngcairo size 1200,900 font 'sans,11'
set output '$png'
set multiplot layout 2,1 title "driveline.urdf, speeds held (1st gear, 40 N m): order 2 of a 4-cylinder at the gearbox input"
set grid
set key outside right top
set xrange [1000:4200]
set logscale y
set xlabel 'engine speed [rpm]'
set ylabel 'order-2 torque [N m]'
plot '$tmp/driveline_order2.dat' using 1:2 with points pt 7 ps 1.5 lc rgb '#d62728' title 'locked, measured', \
     '' using 1:3 with lines dt 2 lw 1.5 lc rgb '#d62728' title 'locked, estimate', \
     '' using 1:4 with points pt 7 ps 1.5 lc rgb '#1f77b4' title 'absorber, measured', \
     '' using 1:5 with lines dt 2 lw 1.5 lc rgb '#1f77b4' title 'absorber, estimate'
unset logscale y
set ylabel 'absorber: measured / estimate'
set yrange [0.7:1.3]
plot '$tmp/driveline_order2.dat' using 1:(\$4/\$5) with linespoints pt 7 lw 2 lc rgb '#1f77b4' title 'measured / estimate', \
     '' using 1:(1+\$6) with lines dt 2 lw 1.5 lc rgb '#000000' title 'tolerance', \
     '' using 1:(1-\$6) with lines dt 2 lw 1.5 lc rgb '#000000' notitle
unset multiplot
GP
echo "wrote $png"
