# fig4_k3: Fig. 4: inverse mobility against φ with C (φ_J - φ)^(-γ), φ_J free and fixed
# gnuplot fig4_k3.gp writes fig4_k3.png; gnuplot -e "fmt='svg'" fig4_k3.gp writes fig4_k3.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig4_k3.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1300,650 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1300,650 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 1,2 title 'k = 3, box 120 × 15 × 15: inverse mobility 1/μ_m' font ',13'
set logscale y
set xlabel 'φ'
set ylabel '1/μ_m  (F per V)'
set title '(a) against φ'
set xrange [0:*]
set samples 400
set key top left
plot 'fig4_k3.dat' u 1:2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured', \
     (x < 0.48 ? 2.402270918*(0.48 - x)**(-1.488912092) : 1/0) w l lw 2 dt 2 lc rgb '#2ca02c' t 'φ_J = 0.48 fixed, γ = 1.49(4)'
set title '(b) against φ_J - φ, φ_J = 0.48 fixed'
set logscale xy
set xrange [*:*]
set xlabel '0.48 - φ'
set key top right
plot 'fig4_k3.dat' u (0.48-$1):2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured', \
     2.402270918*x**(-1.488912092) w l lw 2 dt 2 lc rgb '#2ca02c' t 'fit, γ = 1.489', \
     2.402270918*x**(-1.75) w l lc rgb '#7f7f7f' t 'the paper: γ = 1.75'
unset multiplot
