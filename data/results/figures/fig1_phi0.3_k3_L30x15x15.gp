# fig1_phi0.3_k3_L30x15x15: Fig. 1: unit grain velocities within the field radius, x-y projection, aligned (< 0.2π of +x) in red
# gnuplot fig1_phi0.3_k3_L30x15x15.gp writes fig1_phi0.3_k3_L30x15x15.png; gnuplot -e "fmt='svg'" fig1_phi0.3_k3_L30x15x15.gp writes fig1_phi0.3_k3_L30x15x15.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig1_phi0.3_k3_L30x15x15.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1200,680 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1200,680 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 1,2 title "φ = 0.3, k = 3, box 30 × 15 × 15: unit grain velocities (LAB frame), x–y projection\ndisc: the intruder; dashed circle: the field radius" font ',13'
set size ratio -1
set xlabel 'x - x_{int}  (R_1)'
set ylabel 'y - y_{int}  (R_1)'
set xrange [-8.5:8.5]
set yrange [-8.5:8.5]
set key below horizontal box opaque
set object 1 circle at 0,0 size 1.5 fc rgb '#444444' fs solid 0.4 noborder
set object 2 circle at 0,0 size 7.5 fs empty border lc rgb '#888888' dt 2
set title '(a) F = 10: 1276 of 7968 aligned (16.0%, 8 seeds)'
plot 'fig1_phi0.3_k3_L30x15x15_F10.dat' u 1:2:($5 < 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lc rgb '#bbbbbb' t 'not aligned', \
     '' u 1:2:($5 > 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lw 2 lc rgb '#d62728' t 'aligned: angle with +x < 0.2π'
set title '(b) F = 1000: 7619 of 7619 aligned (100.0%, 8 seeds)'
plot 'fig1_phi0.3_k3_L30x15x15_F1000.dat' u 1:2:($5 < 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lc rgb '#bbbbbb' t 'not aligned', \
     '' u 1:2:($5 > 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lw 2 lc rgb '#d62728' t 'aligned: angle with +x < 0.2π'
unset multiplot
