set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.1.png'
set xrange [0.5:5000]
set title 'phi = 0.1, box 60 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.1.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     'fig3_phi0.1.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'k = 5', \
     4.614273246*((x/35.50128488)**(-2*1.033744332) + (x/35.50128488)**(-2*0.4901623968))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 1.03(6), a_2 = 0.49(1)', \
     0.1351428457*x w l dt 2 lc rgb '#1f77b4' t 'V = c_1 F', 0.7485075865*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.1_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'F_{cross} = 30.7, V_{cross} = 4.15', \
     4.365677794*((x/72.67378294)**(-2*1.19512473) + (x/72.67378294)**(-2*0.5095058236))**(-1.0/2) w l lw 2 lc rgb '#d62728' t 'fit: a_1 = 1.20(4), a_2 = 0.51(1)', \
     0.05867529273*x w l dt 2 lc rgb '#d62728' t 'V = c_1 F', 0.5394363645*x**0.5 w l dt 4 lc rgb '#d62728' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.1_cross_k5.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#d62728' t 'F_{cross} = 84.5, V_{cross} = 4.96'
