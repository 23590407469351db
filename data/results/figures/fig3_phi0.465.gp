set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.465.png'
set title 'phi = 0.465: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.465.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     0.2738720659*((x/105.4532858)**(-2*3.826017384) + (x/105.4532858)**(-2*1.633683547))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 3.83(38), a_2 = 1.63(5)', \
     0.002829019112*x w l dt 2 lc rgb '#1f77b4' t 'V = c_1 F', 3260.329238*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.465_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'F_{cross} = 1.33e+12, V_{cross} = 3.76e+09'
