# fig5_phi0.1_k3_L30x15x15: Fig. 5: transverse d_rms(t) log-log with t^{1/2}, and its local exponent (lines: the seed-averaged curve; no late-time error bars: no per-seed series (seed_NNN.csv))
# gnuplot fig5_phi0.1_k3_L30x15x15.gp writes fig5_phi0.1_k3_L30x15x15.png; gnuplot -e "fmt='svg'" fig5_phi0.1_k3_L30x15x15.gp writes fig5_phi0.1_k3_L30x15x15.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig5_phi0.1_k3_L30x15x15.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1300,820 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1300,820 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 1,2 title 'φ = 0.1, k = 3, box 30 × 15 × 15: transverse displacement of the intruder' font ',13'
set tmargin 3.9
set bmargin 13.5
set title "(a) d_{rms}(t)\nlegend: late-time exponent [expanded 95%] (regime)"
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 't'
set ylabel 'd_{rms}  (R_1)'
set key below vertical Left reverse font ',10'
plot 'fig5_phi0.1_k3_L30x15x15.dat' index 0 u 1:2 w l lw 1.5 lc rgb '#1f77b4' t 'F = 1 (superdiffusive)', \
     'fig5_phi0.1_k3_L30x15x15.dat' index 1 u 1:2 w l lw 1.5 lc rgb '#d62728' t 'F = 3 (superdiffusive)', \
     'fig5_phi0.1_k3_L30x15x15.dat' index 2 u 1:2 w l lw 1.5 lc rgb '#2ca02c' t 'F = 10 (diffusive)', \
     'fig5_phi0.1_k3_L30x15x15.dat' index 3 u 1:2 w l lw 1.5 lc rgb '#9467bd' t 'F = 30 (superdiffusive)', \
     'fig5_phi0.1_k3_L30x15x15.dat' index 4 u 1:2 w l lw 1.5 lc rgb '#ff7f0e' t 'F = 100 (diffusive)', \
     'fig5_phi0.1_k3_L30x15x15.dat' index 5 u 1:2 w l lw 1.5 lc rgb '#17becf' t 'F = 300 (diffusive)', \
     'fig5_phi0.1_k3_L30x15x15.dat' index 6 u 1:2 w l lw 1.5 lc rgb '#8c564b' t 'F = 1000 (subdiffusive)', \
     'fig5_phi0.1_k3_L30x15x15.dat' index 7 u 1:2 w l lw 1.5 lc rgb '#e377c2' t 'F = 2500 (diffusive)', \
     1.69551202*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 't^{1/2}'
set title "(b) local exponent, colours as in (a)\nno late-time error bars: no per-seed series (seed\\_NNN.csv)"
unset logscale
set logscale x
set format y '%g'
set ylabel 'd ln d_{rms} / d ln t'
set yrange [-0.2:1.6]
set key below vertical Left reverse font ',10'
plot 0.5 w l lw 2 lc rgb '#000000' t 'diffusive: 1/2', 0.15 w l dt 3 lc rgb '#7f7f7f' t 'trapped: < 0.15', 0.35 w l dt 2 lc rgb '#7f7f7f' t 'subdiffusive: < 0.35', \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 0 u 1:2 w lp pt 7 ps 0.7 lc rgb '#1f77b4' notitle, \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 1 u 1:2 w lp pt 7 ps 0.7 lc rgb '#d62728' notitle, \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 2 u 1:2 w lp pt 7 ps 0.7 lc rgb '#2ca02c' notitle, \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 3 u 1:2 w lp pt 7 ps 0.7 lc rgb '#9467bd' notitle, \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 4 u 1:2 w lp pt 7 ps 0.7 lc rgb '#ff7f0e' notitle, \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 5 u 1:2 w lp pt 7 ps 0.7 lc rgb '#17becf' notitle, \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 6 u 1:2 w lp pt 7 ps 0.7 lc rgb '#8c564b' notitle, \
     'fig5_phi0.1_k3_L30x15x15_exponent.dat' index 7 u 1:2 w lp pt 7 ps 0.7 lc rgb '#e377c2' notitle
unset multiplot
