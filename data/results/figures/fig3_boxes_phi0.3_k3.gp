# fig3_boxes_phi0.3_k3: Fig. 3 against the box length Lx (same φ, k, ξ, cross-section): V_s(F) log-log with F^{1/2}, and the local slope d ln V_s / d ln F between consecutive forces with 1 and 1/2 (error bars: s.e.)
# gnuplot fig3_boxes_phi0.3_k3.gp writes fig3_boxes_phi0.3_k3.png; gnuplot -e "fmt='svg'" fig3_boxes_phi0.3_k3.gp writes fig3_boxes_phi0.3_k3.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig3_boxes_phi0.3_k3.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1300,760 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1300,760 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 1,2 title 'φ = 0.3, k = 3, cross-section 15 × 15: V_s(F) against the box length L_x' font ',13'
set tmargin 2.7
set bmargin 8.5
set title "(a) V_s(F)" font ',10'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'F  (u / R_1)'
set ylabel 'V_s  (R_1 per unit time)'
set key below vertical Left reverse font ',10'
plot 'fig3_boxes_phi0.3_k3.dat' index 0 u ($1*0.9615384615):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' t 'L_x = 30', '' index 0 u ($1*0.9615384615):2 w l lw 1 lc rgb '#1f77b4' notitle, \
     'fig3_boxes_phi0.3_k3.dat' index 1 u ($1*1):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' t 'L_x = 60', '' index 1 u ($1*1):2 w l lw 1 lc rgb '#d62728' notitle, \
     'fig3_boxes_phi0.3_k3.dat' index 2 u ($1*1.04):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#2ca02c' t 'L_x = 120', '' index 2 u ($1*1.04):2 w l lw 1 lc rgb '#2ca02c' notitle, \
     0.433243404*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 'F^{1/2} (through L_x = 120, F = 2500)'
set title '(b) local slope between consecutive forces, colours as in (a)' font ',10'
unset logscale
set logscale x
set format y '%g'
set xlabel 'F_{mid} = (F_1 F_2)^{1/2}'
set ylabel 'd ln V_s / d ln F'
set key below vertical Left reverse font ',10'
plot 1 w l lw 2 dt 2 lc rgb '#000000' t 'slope 1 (V = c_1 F)', 0.5 w l lw 2 dt 4 lc rgb '#000000' t 'slope 1/2 (V = c_2 F^{1/2})', \
     'fig3_boxes_phi0.3_k3_slope.dat' index 0 u ($1*0.9615384615):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' notitle, '' index 0 u ($1*0.9615384615):2 w l lw 1 lc rgb '#1f77b4' notitle, \
     'fig3_boxes_phi0.3_k3_slope.dat' index 1 u ($1*1):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#d62728' notitle, '' index 1 u ($1*1):2 w l lw 1 lc rgb '#d62728' notitle, \
     'fig3_boxes_phi0.3_k3_slope.dat' index 2 u ($1*1.04):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '#2ca02c' notitle, '' index 2 u ($1*1.04):2 w l lw 1 lc rgb '#2ca02c' notitle
unset multiplot
