set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.3_L60x15x15.png'
set xrange [5:5000]
set title 'phi = 0.3, box 60 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.3_L60x15x15.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     3.775290164*((x/89.22177485)**(-2*1.118382151) + (x/89.22177485)**(-2*0.5392477249))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 1.12(3), a_2 = 0.54(1)', \
     0.03737842891*x w l dt 2 lc rgb '#1f77b4' t 'V = c_1 F', 0.4592382087*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.3_L60x15x15_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'F_{cross} = 151, V_{cross} = 5.64'
