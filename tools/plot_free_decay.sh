#!/usr/bin/env bash
# Makes docs/img/free_decay.png: the free decay of a 1 kg mass on a linear
# SID mount (tg(phi) = 0.1, omega_1 = omega_2 = 2 1/s) at 5, 20 and 80 Hz,
# from the acceptance test tests/ode/ode_free_decay_test.c, which writes
# its histories and per-cycle ratios when SIDCAR_FREE_DECAY_DATA is set.
# Usage: tools/plot_free_decay.sh [build-dir [output.png]]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
png="${2:-$root/docs/img/free_decay.png}"
test_exe="$build/tests/ode/ode_free_decay_test"
if [[ ! -x "$test_exe" ]]; then
  cmake -S "$root" -B "$build" >/dev/null
  cmake --build "$build" -j2 --target ode_free_decay_test >/dev/null
fi
command -v gnuplot >/dev/null || { echo "gnuplot is not installed" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
SIDCAR_FREE_DECAY_DATA="$tmp/free_decay.dat" "$test_exe" test_free_decay >/dev/null
# Data blocks (gnuplot index): 0-2 SID released at 5, 20, 80 Hz; 3-5 SID
# rested then pulled; 6-8 viscous tuned at 5 Hz; 9 the per-cycle ratios.
gnuplot <<GP
set terminal pngcairo size 1400,1000 font 'sans,11'
set output '$png'
set datafile missing '?'
set multiplot layout 2,1 title "Free decay on a linear SID mount, tg(phi) = 0.1, omega_1 = omega_2 = 2 1/s, 1 kg (released from x_0 at t = 0)"
set grid
set key outside right top
set xlabel 'cycles  t f'
set ylabel 'x / x_0'
set xrange [0:8]
set yrange [-1:1]
isd(n) = exp(-pi * 0.1 * n)
plot isd(x) dt 2 lc rgb '#777777' lw 1.5 title 'complex stiffness envelope exp(-pi tg n)', \
     -isd(x) dt 2 lc rgb '#777777' lw 1.5 notitle, \
     '$tmp/free_decay.dat' index 0 with lines lw 1.5 lc rgb '#1f77b4' title 'SID released,  5 Hz', \
     '' index 2 with lines lw 1.5 lc rgb '#d62728' title 'SID released, 80 Hz', \
     '' index 5 with lines lw 1.2 lc rgb '#2ca02c' title 'SID rested then pulled, 80 Hz', \
     '' index 8 with lines lw 1.0 lc rgb '#9467bd' title 'viscous tuned at 5 Hz, 80 Hz'
set xlabel 'cycle n'
set ylabel 'amplitude ratio  A_n / A_{n-1}'
set xrange [0.5:10.5]
set yrange [0:1.05]
set xtics 1
plot '$tmp/free_decay.dat' index 9 using 1:2 with linespoints pt 7 lc rgb '#1f77b4' title 'SID released,  5 Hz', \
     '' index 9 using 1:3 with linespoints pt 7 lc rgb '#ff7f0e' title 'SID released, 20 Hz', \
     '' index 9 using 1:4 with linespoints pt 7 lc rgb '#d62728' title 'SID released, 80 Hz', \
     '' index 9 using 1:5 with linespoints pt 6 dt 3 lc rgb '#1f77b4' title 'SID rested,  5 Hz', \
     '' index 9 using 1:6 with linespoints pt 6 dt 3 lc rgb '#ff7f0e' title 'SID rested, 20 Hz', \
     '' index 9 using 1:7 with linespoints pt 6 dt 3 lc rgb '#d62728' title 'SID rested, 80 Hz', \
     '' index 9 using 1:8 with linespoints pt 4 dt 2 lc rgb '#555555' title 'viscous at 5 Hz:  5 Hz', \
     '' index 9 using 1:9 with linespoints pt 4 dt 2 lc rgb '#8c564b' title 'viscous at 5 Hz: 20 Hz', \
     '' index 9 using 1:10 with linespoints pt 4 dt 2 lc rgb '#9467bd' title 'viscous at 5 Hz: 80 Hz', \
     0.7304 lw 2 lc rgb '#000000' title 'complex stiffness exp(-pi tg) = 0.730'
unset multiplot
GP
echo "wrote $png"
