set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig1_phi0.35_k5.png'
set multiplot layout 1,1
set size ratio -1
set xlabel 'x - x_{int} (R_1)'
set ylabel 'y - y_{int} (R_1)'
set xrange [-8.5:8.5]
set yrange [-8.5:8.5]
unset key
set title 'phi = 0.35, k = 5, box 30 x 15 x 15, F = 5, COM frame: 893 of 8798 aligned (10.2%, 8 seeds)' font ',9'
set object 1 circle at 0,0 size 2.5 fc rgb '#444444' fs solid 0.4 noborder
set object 2 circle at 0,0 size 7.5 fs empty border lc rgb '#888888' dt 2
plot 'fig1_phi0.35_k5_F5.dat' u 1:2:($5 < 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lc rgb '#bbbbbb', \
     '' u 1:2:($5 > 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lw 2 lc rgb '#d62728'
unset multiplot
