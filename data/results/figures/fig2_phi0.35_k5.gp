# fig2_phi0.35_k5: Fig. 2: V(t) averaged over seeds (band: standard error), one curve per F
# gnuplot fig2_phi0.35_k5.gp writes fig2_phi0.35_k5.png; gnuplot -e "fmt='svg'" fig2_phi0.35_k5.gp writes fig2_phi0.35_k5.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig2_phi0.35_k5.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1100,700 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1100,700 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set title 'φ = 0.35, k = 5, box 30 × 15 × 15: intruder velocity V(t), mean over seeds (band: ± s.e.)'
set xlabel 't  (units of (m R_1^2/u)^{1/2})'
set ylabel 'V(t)  (R_1 per unit time)'
set key outside right top
plot 'fig2_phi0.35_k5.dat' index 0 u 1:($2-$3):($2+$3) w filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, '' index 0 u 1:2 w l lw 1.5 lc rgb '#1f77b4' t 'F = 2', \
     'fig2_phi0.35_k5.dat' index 1 u 1:($2-$3):($2+$3) w filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, '' index 1 u 1:2 w l lw 1.5 lc rgb '#d62728' t 'F = 5'
