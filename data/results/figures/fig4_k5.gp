# fig4_k5: Fig. 4: inverse mobility against φ with C (φ_J - φ)^(-γ), φ_J free and fixed
# gnuplot fig4_k5.gp writes fig4_k5.png; gnuplot -e "fmt='svg'" fig4_k5.gp writes fig4_k5.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'fig4_k5.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1300,650 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1300,650 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 1,2 title 'k = 5, box 30 × 15 × 15: inverse mobility 1/μ_m' font ',13'
set logscale y
set xlabel 'φ'
set ylabel '1/μ_m  (F per V)'
set title '(a) against φ'
set xrange [0:*]
set samples 400
set key top left
plot 'fig4_k5.dat' u 1:2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured', \
     (x < 0.4250659148 ? 6.016666069*(0.4250659148 - x)**(-1.089201645) : 1/0) w l lw 2 lc rgb '#d62728' t 'φ_J = 0.425(10), γ = 1.09(10) free', \
     (x < 0.48 ? 4.951735838*(0.48 - x)**(-1.448169122) : 1/0) w l lw 2 dt 2 lc rgb '#2ca02c' t 'φ_J = 0.48 fixed, γ = 1.45(8)'
set title '(b) against φ_J - φ, φ_J = 0.48 fixed'
set logscale xy
set xrange [*:*]
set xlabel '0.48 - φ'
set key top right
plot 'fig4_k5.dat' u (0.48-$1):2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured', \
     4.951735838*x**(-1.448169122) w l lw 2 dt 2 lc rgb '#2ca02c' t 'fit, γ = 1.448', \
     4.951735838*x**(-1.75) w l lc rgb '#7f7f7f' t 'the paper: γ = 1.75'
unset multiplot
