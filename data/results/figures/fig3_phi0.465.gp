set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.465.png'
set xrange [0.5:5000]
set title 'phi = 0.465, box 30 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.465.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     'fig3_phi0.465.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'k = 5', \
     (x > 88.17523203 ? 0.001396587737*(x - 88.17523203)**1.082692464 : 1/0) w l lw 2 dt 2 lc rgb '#d62728' t 'creep fit: F_c = 88.2(0.93), beta = 1.08(1), rejected by chi2'
