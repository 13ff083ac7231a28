# gnuplot -e "datafile='/tmp/loss_angle.dat'" tools/research/loss_angle.gp (from the repository root;
# the data from tools/research/loss_angle_table.c)
set terminal pngcairo size 900,680 font ",11"
set output "docs/img/loss_angle.png"
set logscale x
set xlabel "frequency [Hz]"
set ylabel "loss angle [deg]"
set y2label "storage modulus / k"
set y2tics
set ytics nomirror
set yrange [0:16]
set y2range [0:3]
set key outside below maxrows 4
set grid
set title "Imposed sine, steady: loss angle (lines) and storage / k (dashed), tg = 0.2"
plot datafile u 1:2 w lp lw 2 t "SID paper's law (exact)", \
     "" u 1:4 w lp lw 2 t "SID reversal", \
     "" u 1:6 w lp lw 2 t "Prony ladder, 4 states", \
     "" u 1:8 w lp lw 2 t "Prony ladder, 8 states", \
     "" u 1:10 w lp lw 2 t "SID tracking", \
     "" u 1:12 w l lw 2 t "viscous (c = k tg / 2 pi 10 Hz)", \
     "" u 1:7 axes x1y2 w l dt 2 lc 3 t "ladder 4: storage / k", \
     "" u 1:9 axes x1y2 w l dt 2 lc 4 t "ladder 8: storage / k"
