set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig5_phi0.465_k5.png'
set multiplot layout 1,2
set title '(a) phi = 0.465, k = 5, box 60 x 15 x 15'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 't'
set ylabel 'd_{rms}  (R_1)'
set key bottom right font ',10'
plot 'fig5_phi0.465_k5.dat' index 0 u 1:2 w l lw 1.5 lc rgb '#1f77b4' t 'F = 3: 0.07 [-0.59, 0.76] (trapped)', \
     'fig5_phi0.465_k5.dat' index 1 u 1:2 w l lw 1.5 lc rgb '#d62728' t 'F = 10: 0.14 [-0.10, 0.56] (trapped)', \
     'fig5_phi0.465_k5.dat' index 2 u 1:2 w l lw 1.5 lc rgb '#2ca02c' t 'F = 100: 0.50 [0.35, 0.76] (diffusive)', \
     'fig5_phi0.465_k5.dat' index 3 u 1:2 w l lw 1.5 lc rgb '#9467bd' t 'F = 400: 0.92 [0.39, 1.38] (superdiffusive)', \
     'fig5_phi0.465_k5.dat' index 4 u 1:2 w l lw 1.5 lc rgb '#ff7f0e' t 'F = 1500: 0.95 [0.87, 1.30] (superdiffusive)', \
     'fig5_phi0.465_k5.dat' index 5 u 1:2 w l lw 1.5 lc rgb '#17becf' t 'F = 2500: 0.45 [0.30, 0.69] (diffusive)', \
     0.03681427487*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 't^{1/2}'
set title '(b) local exponent (lines: the seed-averaged curve; bars: late-time bootstrap over seeds)' font ',10'
unset logscale
set logscale x
set format y '%g'
set ylabel 'd ln d_{rms} / d ln t'
set yrange [-0.2:1.6]
set key top right font ',9'
plot 0.5 w l lw 2 lc rgb '#000000' t 'diffusive 1/2', 0.15 w l dt 3 lc rgb '#7f7f7f' t 'trapped < 0.15', 0.35 w l dt 2 lc rgb '#7f7f7f' t 'subdiffusive < 0.35', \
     'fig5_phi0.465_k5_exponent.dat' index 0 u 1:2 w lp pt 7 ps 0.7 lc rgb '#1f77b4' t 'F = 3', \
     'fig5_phi0.465_k5_late.dat' every ::0::0 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#1f77b4' t 'late t >= 4: bootstrap median, expanded 95%', \
     'fig5_phi0.465_k5_exponent.dat' index 1 u 1:2 w lp pt 7 ps 0.7 lc rgb '#d62728' t 'F = 10', \
     'fig5_phi0.465_k5_late.dat' every ::1::1 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#d62728' notitle, \
     'fig5_phi0.465_k5_exponent.dat' index 2 u 1:2 w lp pt 7 ps 0.7 lc rgb '#2ca02c' t 'F = 100', \
     'fig5_phi0.465_k5_late.dat' every ::2::2 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#2ca02c' notitle, \
     'fig5_phi0.465_k5_exponent.dat' index 3 u 1:2 w lp pt 7 ps 0.7 lc rgb '#9467bd' t 'F = 400', \
     'fig5_phi0.465_k5_late.dat' every ::3::3 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#9467bd' notitle, \
     'fig5_phi0.465_k5_exponent.dat' index 4 u 1:2 w lp pt 7 ps 0.7 lc rgb '#ff7f0e' t 'F = 1500', \
     'fig5_phi0.465_k5_late.dat' every ::4::4 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#ff7f0e' notitle, \
     'fig5_phi0.465_k5_exponent.dat' index 5 u 1:2 w lp pt 7 ps 0.7 lc rgb '#17becf' t 'F = 2500', \
     'fig5_phi0.465_k5_late.dat' every ::5::5 u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '#17becf' notitle
unset multiplot
