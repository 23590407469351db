# ts_xi_phi0.3: T_s(ξ) log-log: the fitted power law and the paper's ξ^{4/3}
# gnuplot ts_xi_phi0.3.gp writes ts_xi_phi0.3.png; gnuplot -e "fmt='svg'" ts_xi_phi0.3.gp writes ts_xi_phi0.3.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'ts_xi_phi0.3.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1000,700 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1000,700 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set title 'φ = 0.3, no intruder, box 20 × 20 × 20: heated grain temperature'
set logscale xy
set xlabel 'ξ'
set ylabel 'T_s  (u / k_B)'
set xtics (0.25, 0.5, 1, 2, 4)
set format x '%g'
set key top left
set xrange [0.1666666667:6]
plot 'ts_xi_phi0.3.dat' u 1:2:3 w yerrorbars pt 7 ps 1.3 lc rgb '#1f77b4' t 'measured', \
     0.7673440807*x**1.434616069 w l lw 2 lc rgb '#d62728' t 'fit: β = 1.435 ± 0.001 (scatter-scaled ± 0.013)', \
     0.7673440807*x**(4.0/3) w l dt 2 lw 2 lc rgb '#000000' t 'the paper: ξ^{4/3} (through the fit at ξ = 1)'
