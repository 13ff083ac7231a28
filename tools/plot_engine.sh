#!/usr/bin/env bash
# Plots a powertrain run (sidcar run vehicles/powertrain.urdf --scenario
# ...): DIR/mount_forces.png (the vertical and fore-aft force of every
# mount against time) and DIR/engine_speed.png (engine speed, with the
# starter and gas torque), through gnuplot. Usage: tools/plot_engine.sh DIR
set -euo pipefail
dir=${1:?usage: tools/plot_engine.sh RUN_DIR (with channels.csv)}
csv=$dir/channels.csv
[[ -f $csv ]] || { echo "plot_engine: no $csv" >&2; exit 2; }
command -v gnuplot >/dev/null || { echo "plot_engine: gnuplot is not installed (tools/debian-packages.txt: gnuplot-nox)" >&2; exit 2; }
# column number of a header name (1-based), 0 if absent
col() { head -1 "$csv" | tr ',' '\n' | grep -nxF -- "$1" | cut -d: -f1 | head -1 || true; }
speed=$(head -1 "$csv" | tr ',' '\n' | grep -n 'engine.*speed' | cut -d: -f1 | head -1)
[[ -n $speed ]] || { echo "plot_engine: $csv has no engine speed column" >&2; exit 2; }
mounts=$(head -1 "$csv" | tr ',' '\n' | grep -o '^[A-Za-z0-9_]*\.force_world_z\[N\]$' | sed 's/\.force_world_z\[N\]$//')
plots=""
for m in $mounts; do
  z=$(col "$m.force_world_z[N]"); x=$(col "$m.force_world_x[N]")
  plots+="'$csv' every ::1 using 1:$z with lines title '$m z', "
  plots+="'$csv' every ::1 using 1:$x with lines dt 2 title '$m x', "
done
gas=$(col "engine.gas_torque[N*m]"); st=$(col "engine.starter_torque[N*m]")
gnuplot <<GP
set datafile separator ','
set terminal pngcairo size 1200,700 noenhanced
set grid
set xlabel 't [s]'
set output '$dir/mount_forces.png'
set ylabel 'force on the block, world axes [N]'
set title 'mount forces'
plot ${plots%, }
set output '$dir/engine_speed.png'
set title 'engine speed'
set ylabel 'engine speed [rpm]'
set y2label 'torque [N m]'
set y2tics
plot '$csv' every ::1 using 1:$speed with lines lw 2 title 'engine speed', \
     '$csv' every ::1 using 1:${st:-0} axes x1y2 with lines title 'starter torque', \
     '$csv' every ::1 using 1:${gas:-0} axes x1y2 with lines lc rgb '#80808080' title 'gas torque'
GP
echo "$dir/mount_forces.png"
echo "$dir/engine_speed.png"
