set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_phi0.3.png'
set xrange [0.5:5000]
set title 'phi = 0.3, box 60 x 15 x 15: steady intruder velocity'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right
plot 'fig3_phi0.3.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     'fig3_phi0.3.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'k = 5', \
     4.165379114*((x/103.6210349)**(-2*1.085189162) + (x/103.6210349)**(-2*0.5374899624))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'fit: a_1 = 1.09(3), a_2 = 0.54(1)', \
     0.03538327943*x w l dt 2 lc rgb '#1f77b4' t 'V = c_1 F', 0.4649259367*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.3_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'F_{cross} = 173, V_{cross} = 6.11', \
     3.16267402*((x/163.0261309)**(-2*1.04541124) + (x/163.0261309)**(-2*0.5774791213))**(-1.0/2) w l lw 2 lc rgb '#d62728' t 'fit: a_1 = 1.05(2), a_2 = 0.58(1)', \
     0.01623993342*x w l dt 2 lc rgb '#d62728' t 'V = c_1 F', 0.3139701865*x**0.5 w l dt 4 lc rgb '#d62728' t 'V = c_2 F^{1/2}', \
     'fig3_phi0.3_cross_k5.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#d62728' t 'F_{cross} = 374, V_{cross} = 6.07'
