set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.3_L120x15x15.png'
set xrange [5:5000]
set title 'phi = 0.3, box 120 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.3_L120x15x15.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     5.047441851*((x/133.2266375)**(-2*1.089488894) + (x/133.2266375)**(-2*0.5013523094))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 1.09(3), a_2 = 0.50(1)', \
     0.03641242019*x w l dt 2 lc rgb '#1f77b4' t 'V = c_1 F', 0.4497480874*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.3_L120x15x15_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'F_{cross} = 153, V_{cross} = 5.56'
