#!/usr/bin/env bash
# Plots a global-car run (sidcar run vehicles/global_car.urdf --scenario
# ...), through gnuplot: DIR/mount_forces.png (the vertical and fore-aft
# force of every mount on the powertrain against time), DIR/speeds.png
# (engine and vehicle speed, clutch slip) and DIR/driveline.png (clutch,
# gear-mesh and half-shaft torques). Usage: tools/plot_car.sh DIR
set -euo pipefail
dir=${1:?usage: tools/plot_car.sh RUN_DIR (with channels.csv)}
csv=$dir/channels.csv
[[ -f $csv ]] || { echo "plot_car: no $csv" >&2; exit 2; }
command -v gnuplot >/dev/null || { echo "plot_car: gnuplot is not installed (tools/debian-packages.txt: gnuplot-nox)" >&2; exit 2; }
# column number of a header name (1-based); exits 2 naming it if absent
col() {
  local c
  c=$(head -1 "$csv" | tr ',' '\n' | grep -nxF -- "$1" | cut -d: -f1 | head -1 || true)
  [[ -n $c ]] || { echo "plot_car: $csv has no column '$1'" >&2; exit 2; }
  echo "$c"
}
mounts=$(head -1 "$csv" | tr ',' '\n' | grep -o '^mount_[A-Za-z0-9_]*\.force_world_z\[N\]$' | sed 's/\.force_world_z\[N\]$//')
[[ -n $mounts ]] || { echo "plot_car: $csv has no mount_* bushings" >&2; exit 2; }
plots=""
for m in $mounts; do
  z=$(col "$m.force_world_z[N]"); x=$(col "$m.force_world_x[N]")
  plots+="'$csv' every ::1 using 1:$z with lines title '$m z', "
  plots+="'$csv' every ::1 using 1:$x with lines dt 2 title '$m x', "
done
rpm=$(col "engine.engine_speed[rpm]"); v=$(col "vehicle.speed[m/s]")
slip=$(col "clutch.slip[rad/s]"); ctq=$(col "clutch.torque[N*m]")
gear=""
for g in $(head -1 "$csv" | tr ',' '\n' | grep -o '^[A-Za-z0-9_]*\.torque\[N\*m\]$' | grep -v '^clutch\.\|^brake_\|^halfshaft_\|^engine\.\|^twist_beam\.' | sed 's/\.torque\[N\*m\]$//'); do
  gear+="'$csv' every ::1 using 1:$(col "$g.torque[N*m]") with lines title 'mesh $g (on its output)', "
done
hs=""
for h in $(head -1 "$csv" | tr ',' '\n' | grep -o '^halfshaft_[a-z]*\.torque\[N\*m\]$' | sed 's/\.torque\[N\*m\]$//'); do
  hs+="'$csv' every ::1 using 1:$(col "$h.torque[N*m]") with lines lw 2 title '$h', "
done
gnuplot <<GP
set datafile separator ','
set terminal pngcairo size 1200,700 noenhanced
set grid
set xlabel 't [s]'
set output '$dir/mount_forces.png'
set ylabel 'force on the powertrain, world axes [N]'
set title 'mount forces'
plot ${plots%, }
set output '$dir/speeds.png'
set title 'engine and vehicle speed'
set ylabel 'engine speed [rpm], clutch slip [rpm]'
set y2label 'vehicle speed [km/h]'
set y2tics
plot '$csv' every ::1 using 1:$rpm with lines lw 2 title 'engine speed', \
     '$csv' every ::1 using 1:(\$$slip*30/pi) with lines title 'clutch slip', \
     '$csv' every ::1 using 1:(\$$v*3.6) axes x1y2 with lines lw 2 title 'vehicle speed'
set output '$dir/driveline.png'
set title 'driveline torques'
set ylabel 'torque [N m]'
unset y2label
unset y2tics
plot '$csv' every ::1 using 1:$ctq with lines lw 2 title 'clutch (on the disc)', ${gear}${hs%, }
GP
echo "$dir/mount_forces.png"
echo "$dir/speeds.png"
echo "$dir/driveline.png"
