set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig2_phi0.2_k5.png'
set title 'phi = 0.2, k = 5, box 30 x 15 x 15: intruder velocity V(t) (mean over seeds)'
set xlabel 't  (units of (m R_1^2/u)^{1/2})'
set ylabel 'V(t)  (R_1 per unit time)'
set key outside right top
plot 'fig2_phi0.2_k5.dat' index 0 u 1:($2-$3):($2+$3) w filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, '' index 0 u 1:2 w l lw 1.5 lc rgb '#1f77b4' t 'F = 2', \
     'fig2_phi0.2_k5.dat' index 1 u 1:($2-$3):($2+$3) w filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, '' index 1 u 1:2 w l lw 1.5 lc rgb '#d62728' t 'F = 5'
