set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.465.png'
set xrange [0.5:5000]
set title 'phi = 0.465, box 60 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.465.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     'fig3_phi0.465.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'k = 5', \
     3.30331658*((x/386.6305997)**(-2*2.304570751) + (x/386.6305997)**(-2*0.6337451312))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 2.30(5), a_2 = 0.63(1)', \
     2.29159829*((x/594.3863011)**(-2*2.828526157) + (x/594.3863011)**(-2*0.6489329126))**(-1.0/2) w l lw 2 lc rgb '#d62728' t 'fit: a_1 = 2.83(3), a_2 = 0.65(1)'
