set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig3_boxes_phi0.1_k5.png'
set multiplot layout 1,2
set title '(a) phi = 0.1, k = 5, cross-section 15 x 15: V_s(F) against L_x' font ',10'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key bottom right font ',10'
plot 'fig3_boxes_phi0.1_k5.dat' index 0 u ($1*0.9805806757):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'L_x = 30', '' index 0 u ($1*0.9805806757):2 w l lw 1 lc rgb '#1f77b4' notitle, \
     'fig3_boxes_phi0.1_k5.dat' index 1 u ($1*1.019803903):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'L_x = 60', '' index 1 u ($1*1.019803903):2 w l lw 1 lc rgb '#d62728' notitle, \
     0.526244406*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 'F^{1/2} (through L_x = 60, F = 2500)'
set title '(b) local slope between consecutive forces' font ',10'
unset logscale
set logscale x
set format y '%g'
set xlabel 'F_{mid} = (F_1 F_2)^{1/2}'
set ylabel 'd ln V_s / d ln F'
set key top right font ',10'
plot 1 w l lw 2 dt 2 lc rgb '#000000' t 'slope 1 (V = c_1 F)', 0.5 w l lw 2 dt 4 lc rgb '#000000' t 'slope 1/2 (V = c_2 F^{1/2})', \
     'fig3_boxes_phi0.1_k5_slope.dat' index 0 u ($1*0.9805806757):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'L_x = 30', '' index 0 u ($1*0.9805806757):2 w l lw 1 lc rgb '#1f77b4' notitle, \
     'fig3_boxes_phi0.1_k5_slope.dat' index 1 u ($1*1.019803903):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'L_x = 60', '' index 1 u ($1*1.019803903):2 w l lw 1 lc rgb '#d62728' notitle
unset multiplot
