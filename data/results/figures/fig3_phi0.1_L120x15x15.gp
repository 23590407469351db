# fig3_phi0.1_L120x15x15: Fig. 3: V_s(F) log-log (error bars: s.e. over seeds), crossover fit (solid), asymptotes F and F^{1/2} (dashed), crossover (open square); for a creeping group the fit V = A (F - F_c)^β instead
# gnuplot fig3_phi0.1_L120x15x15.gp writes fig3_phi0.1_L120x15x15.png; gnuplot -e "fmt='svg'" fig3_phi0.1_L120x15x15.gp writes fig3_phi0.1_L120x15x15.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig3_phi0.1_L120x15x15.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1000,800 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1000,800 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set xrange [5:5000]
set title "φ = 0.1, box 120 × 15 × 15: steady intruder velocity"
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key below vertical Left reverse maxrows 4
plot 'fig3_phi0.1_L120x15x15.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     3.768512517*((x/26.69179402)**(-2*1.089531494) + (x/26.69179402)**(-2*0.5073057852))**(-1.0/2) w l lw 2 lc rgb '#1f77b4' t 'k = 3, fit: a_1 = 1.09(12), a_2 = 0.51(1)', \
     0.1380047171*x w l dt 2 lc rgb '#1f77b4' t 'k = 3, V = c_1 F', 0.7565278305*x**0.5 w l dt 4 lc rgb '#1f77b4' t 'k = 3, V = c_2 F^{1/2}', \
     'fig3_phi0.1_L120x15x15_cross_k3.dat' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '#1f77b4' t 'k = 3, crossover: F_{cross} = 30.1, V_{cross} = 4.15'
