# fig1_phi0.1_k3_L70x30x30: Fig. 1: unit grain velocities within the field radius, x-y projection, aligned (< 0.2π of +x) in red; the grains' COM frame above, the lab frame (the paper's) below
# gnuplot fig1_phi0.1_k3_L70x30x30.gp writes fig1_phi0.1_k3_L70x30x30.png; gnuplot -e "fmt='svg'" fig1_phi0.1_k3_L70x30x30.gp writes fig1_phi0.1_k3_L70x30x30.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig1_phi0.1_k3_L70x30x30.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1200,1360 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1200,1360 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 2,2 title "φ = 0.1, k = 3, box 70 × 30 × 30: unit grain velocities (grains' COM frame above, lab frame below), x–y projection\ndisc: the intruder; dashed circle: the field radius" font ',13'
set size ratio -1
set xlabel 'x - x_{int}  (R_1)'
set ylabel 'y - y_{int}  (R_1)'
set xrange [-8.5:8.5]
set yrange [-8.5:8.5]
set key below horizontal box opaque
set object 1 circle at 0,0 size 1.5 fc rgb '#444444' fs solid 0.4 noborder
set object 2 circle at 0,0 size 7.5 fs empty border lc rgb '#888888' dt 2
set title '(a) F = 10, grains'' frame: 11.6% aligned (4 seeds)'
plot 'fig1_phi0.1_k3_L70x30x30_F10.dat' u 1:2:($5 < 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lc rgb '#bbbbbb' t 'not aligned', \
     '' u 1:2:($5 > 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lw 2 lc rgb '#d62728' t 'aligned: angle with +x < 0.2π'
set title '(b) F = 600, grains'' frame: 20.8% aligned (4 seeds)'
plot 'fig1_phi0.1_k3_L70x30x30_F600.dat' u 1:2:($5 < 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lc rgb '#bbbbbb' t 'not aligned', \
     '' u 1:2:($5 > 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lw 2 lc rgb '#d62728' t 'aligned: angle with +x < 0.2π'
set title '(c) F = 10, lab: 12.7% aligned, drift alone 10.8%'
plot 'fig1_phi0.1_k3_L70x30x30_F10.dat' u 1:2:($8 < 0.5 ? 0.8*$6 : 1/0):(0.8*$7) w vectors head size 0.25,20 lc rgb '#bbbbbb' t 'not aligned', \
     '' u 1:2:($8 > 0.5 ? 0.8*$6 : 1/0):(0.8*$7) w vectors head size 0.25,20 lw 2 lc rgb '#d62728' t 'aligned: angle with +x < 0.2π'
set title '(d) F = 600, lab: 94.5% aligned, drift alone 99.1%'
plot 'fig1_phi0.1_k3_L70x30x30_F600.dat' u 1:2:($8 < 0.5 ? 0.8*$6 : 1/0):(0.8*$7) w vectors head size 0.25,20 lc rgb '#bbbbbb' t 'not aligned', \
     '' u 1:2:($8 > 0.5 ? 0.8*$6 : 1/0):(0.8*$7) w vectors head size 0.25,20 lw 2 lc rgb '#d62728' t 'aligned: angle with +x < 0.2π'
unset multiplot
