set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig5_phi0.3_k3.png'
set multiplot layout 1,2
set title '(a) phi = 0.3, k = 3, box 60 x 15 x 15'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 't'
set ylabel 'd_{rms}  (R_1)'
set key bottom right font ',10'
plot 'fig5_phi0.3_k3.dat' index 0 u 1:2 w l lw 1.5 lc rgb '#1f77b4' t 'F = 1: 0.75 [0.37, 0.88] (superdiffusive)', \
     'fig5_phi0.3_k3.dat' index 1 u 1:2 w l lw 1.5 lc rgb '#d62728' t 'F = 3: 0.78 [0.13, 1.49] (superdiffusive)', \
     'fig5_phi0.3_k3.dat' index 2 u 1:2 w l lw 1.5 lc rgb '#2ca02c' t 'F = 10: 1.04 [0.68, 1.18] (superdiffusive)', \
     'fig5_phi0.3_k3.dat' index 3 u 1:2 w l lw 1.5 lc rgb '#9467bd' t 'F = 30: 0.87 [0.01, 1.23] (superdiffusive)', \
     'fig5_phi0.3_k3.dat' index 4 u 1:2 w l lw 1.5 lc rgb '#ff7f0e' t 'F = 100: 0.40 [-0.17, 1.15] (diffusive)', \
     'fig5_phi0.3_k3.dat' index 5 u 1:2 w l lw 1.5 lc rgb '#17becf' t 'F = 300: 0.21 [-0.12, 0.56] (subdiffusive)', \
     'fig5_phi0.3_k3.dat' index 6 u 1:2 w l lw 1.5 lc rgb '#8c564b' t 'F = 1000: 0.43 [0.11, 0.97] (diffusive)', \
     'fig5_phi0.3_k3.dat' index 7 u 1:2 w l lw 1.5 lc rgb '#e377c2' t 'F = 2500: 0.51 [0.09, 0.69] (diffusive)', \
     0.5878862468*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 't^{1/2}'
set title '(b) local exponent (lines: the seed-averaged curve; bars: late-time bootstrap over seeds)' font ',10'
unset logscale
set logscale x
set format y '%g'
set ylabel 'd ln d_{rms} / d ln t'
set yrange [-0.2:1.6]
set key top right font ',9'
plot 0.5 w l lw 2 lc rgb '#000000' t 'diffusive 1/2', 0.15 w l dt 3 lc rgb '#7f7f7f' t 'trapped < 0.15', 0.35 w l dt 2 lc rgb '#7f7f7f' t 'subdiffusive < 0.35', \
     'fig5_phi0.3_k3_exponent.dat' index 0 u 1:2 w lp pt 7 ps 0.7 lc rgb '#1f77b4' t 'F = 1', \
     'fig5_phi0.3_k3_late.dat' every ::0::0 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#1f77b4' t 'late t >= 4: bootstrap median, expanded 95%', \
     'fig5_phi0.3_k3_exponent.dat' index 1 u 1:2 w lp pt 7 ps 0.7 lc rgb '#d62728' t 'F = 3', \
     'fig5_phi0.3_k3_late.dat' every ::1::1 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#d62728' notitle, \
     'fig5_phi0.3_k3_exponent.dat' index 2 u 1:2 w lp pt 7 ps 0.7 lc rgb '#2ca02c' t 'F = 10', \
     'fig5_phi0.3_k3_late.dat' every ::2::2 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#2ca02c' notitle, \
     'fig5_phi0.3_k3_exponent.dat' index 3 u 1:2 w lp pt 7 ps 0.7 lc rgb '#9467bd' t 'F = 30', \
     'fig5_phi0.3_k3_late.dat' every ::3::3 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#9467bd' notitle, \
     'fig5_phi0.3_k3_exponent.dat' index 4 u 1:2 w lp pt 7 ps 0.7 lc rgb '#ff7f0e' t 'F = 100', \
     'fig5_phi0.3_k3_late.dat' every ::4::4 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#ff7f0e' notitle, \
     'fig5_phi0.3_k3_exponent.dat' index 5 u 1:2 w lp pt 7 ps 0.7 lc rgb '#17becf' t 'F = 300', \
     'fig5_phi0.3_k3_late.dat' every ::5::5 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#17becf' notitle, \
     'fig5_phi0.3_k3_exponent.dat' index 6 u 1:2 w lp pt 7 ps 0.7 lc rgb '#8c564b' t 'F = 1000', \
     'fig5_phi0.3_k3_late.dat' every ::6::6 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#8c564b' notitle, \
     'fig5_phi0.3_k3_exponent.dat' index 7 u 1:2 w lp pt 7 ps 0.7 lc rgb '#e377c2' t 'F = 2500', \
     'fig5_phi0.3_k3_late.dat' every ::7::7 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#e377c2' notitle
unset multiplot
