set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.1_L120x15x15.png'
set xrange [5:5000]
set title 'phi = 0.1, box 120 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.1_L120x15x15.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     3.768512517*((x/26.69179402)**(-2*1.089531494) + (x/26.69179402)**(-2*0.5073057852))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 1.09(12), a_2 = 0.51(1)', \
     0.1380047171*x w l dt 2 lc rgb '#1f77b4' t 'V = c_1 F', 0.7565278305*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.1_L120x15x15_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'F_{cross} = 30.1, V_{cross} = 4.15'
