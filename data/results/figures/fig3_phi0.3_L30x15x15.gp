set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.3_L30x15x15.png'
set xrange [0.5:5000]
set title 'phi = 0.3, box 30 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.3_L30x15x15.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     'fig3_phi0.3_L30x15x15.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'k = 5', \
     1.78369512*((x/38.01271551)**(-2*1.304955804) + (x/38.01271551)**(-2*0.656112777))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 1.30(3), a_2 = 0.66(0)', \
     0.03472104922*x w l dt 2 lc rgb '#1f77b4' t 'V = c_1 F', 0.5416203668*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.3_L30x15x15_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'F_{cross} = 243, V_{cross} = 8.45', \
     3.531268743*((x/170.865514)**(-2*1.038877725) + (x/170.865514)**(-2*0.5861618866))**(-1.0/2) w l lw 2 lc rgb '#d62728' t 'fit: a_1 = 1.04(2), a_2 = 0.59(1)', \
     0.01683511978*x w l dt 2 lc rgb '#d62728' t 'V = c_1 F', 0.3510095954*x**0.5 w l dt 4 lc rgb '#d62728' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.3_L30x15x15_cross_k5.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#d62728' t 'F_{cross} = 435, V_{cross} = 7.32'
