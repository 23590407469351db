# fig3_phi0.3_L30x15x15: Fig. 3: V_s(F) log-log (error bars: s.e. over seeds), crossover fit (solid), asymptotes F and F^{1/2} (dashed), crossover (open square); for a creeping group the fit V = A (F - F_c)^β instead
# gnuplot fig3_phi0.3_L30x15x15.gp writes fig3_phi0.3_L30x15x15.png; gnuplot -e "fmt='svg'" fig3_phi0.3_L30x15x15.gp writes fig3_phi0.3_L30x15x15.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig3_phi0.3_L30x15x15.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1000,800 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1000,800 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set xrange [0.5:5000]
set title "φ = 0.3, box 30 × 15 × 15: steady intruder velocity"
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key below vertical Left reverse maxrows 4
plot 'fig3_phi0.3_L30x15x15.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     'fig3_phi0.3_L30x15x15.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'k = 5', \
     1.78369512*((x/38.01271551)**(-2*1.304955804) + (x/38.01271551)**(-2*0.656112777))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'k = 3, fit: a_1 = 1.30(3), a_2 = 0.66(0)', \
     0.03472104922*x w l dt 2 lc rgb '#1f77b4' t 'k = 3, V = c_1 F', 0.5416203668*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'k = 3, V = c_2 F^{1/2}', \
     'fig3_phi0.3_L30x15x15_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'k = 3, crossover: F_{cross} = 243, V_{cross} = 8.45', \
     3.531268743*((x/170.865514)**(-2*1.038877725) + (x/170.865514)**(-2*0.5861618866))**(-1.0/2) w l lw 2 lc rgb '#d62728' t 'k = 5, fit: a_1 = 1.04(2), a_2 = 0.59(1)', \
     0.01683511978*x w l dt 2 lc rgb '#d62728' t 'k = 5, V = c_1 F', 0.3510095954*x**0.5 w l dt 4 lc rgb '#d62728' t 'k = 5, V = c_2 F^{1/2}', \
     'fig3_phi0.3_L30x15x15_cross_k5.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#d62728' t 'k = 5, crossover: F_{cross} = 435, V_{cross} = 7.32'
