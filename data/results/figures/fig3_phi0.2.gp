# fig3_phi0.2: Fig. 3: V_s(F) log-log (error bars: s.e. over seeds), crossover fit (solid), asymptotes F and F^{1/2} (dashed), crossover (open square); for a creeping group the fit V = A (F - F_c)^β instead
# gnuplot fig3_phi0.2.gp writes fig3_phi0.2.png; gnuplot -e "fmt='svg'" fig3_phi0.2.gp writes fig3_phi0.2.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig3_phi0.2.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1000,800 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1000,800 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set xrange [1.5:5000]
set title "φ = 0.2, box 120 × 15 × 15: steady intruder velocity"
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key below vertical Left reverse maxrows 4
plot 'fig3_phi0.2.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     2.923654546*((x/34.61006747)**(-2*1.112564066) + (x/34.61006747)**(-2*0.5275197919))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'k = 3, fit: a_1 = 1.11(3), a_2 = 0.53(0)', \
     0.07126970603*x w l dt 2 lc rgb '#1f77b4' t 'k = 3, V = c_1 F', 0.5594201349*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'k = 3, V = c_2 F^{1/2}', \
     'fig3_phi0.2_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'k = 3, crossover: F_{cross} = 61.6, V_{cross} = 4.39'
