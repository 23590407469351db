# fig3_phi0.465: Fig. 3: V_s(F) log-log (error bars: s.e. over seeds), crossover fit (solid), asymptotes F and F^{1/2} (dashed), crossover (open square); for a creeping group the fit V = A (F - F_c)^β instead; not shown on the log axes: 2 points of k = 3 with V_s ≤ 0 (F = 3, 30)
# gnuplot fig3_phi0.465.gp writes fig3_phi0.465.png; gnuplot -e "fmt='svg'" fig3_phi0.465.gp writes fig3_phi0.465.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig3_phi0.465.'.fmt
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
set title "φ = 0.465, box 30 × 15 × 15: steady intruder velocity\nnot shown on the log axes: 2 points of k = 3 with V_s ≤ 0 (F = 3, 30)"
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key below vertical Left reverse maxrows 4
plot 'fig3_phi0.465.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'k = 3', \
     'fig3_phi0.465.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'k = 5', \
     (x > 88.17523203 ? 0.001396587737*(x - 88.17523203)**1.082692464 : 1/0) w l lw 2 dt 2 lc rgb '#d62728' t 'k = 5, creep fit: F_c = 88.2(0.93), β = 1.08(1), rejected by χ²'
