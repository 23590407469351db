# structure: the grains' structure against time: MSD, non-Gaussian α_2 and self-intermediate scattering F_s(2π/R_1) in their centre-of-mass frame, and ten Wolde's solid-like fraction (mean and 95% t interval over the seeds)
# gnuplot structure.gp writes structure.png; gnuplot -e "fmt='svg'" structure.gp writes structure.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'structure.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1200,900 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1200,900 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 2,2 title 'grains'' structure, no intruder, box 30 × 15 × 15'
set key top left font ',9'
set xlabel 't'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set title '(a) mean-square displacement'
set ylabel 'MSD  (R_1^2)'
plot 'structure_msd.dat' index 0 u 1:3:4 w filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, \
     'structure_msd.dat' index 0 u 1:2 w lines lw 2 lc rgb '#1f77b4' t 'φ = 0.4 (4 seeds)', \
     'structure_msd.dat' index 1 u 1:3:4 w filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, \
     'structure_msd.dat' index 1 u 1:2 w lines lw 2 lc rgb '#d62728' t 'φ = 0.43 (4 seeds)', \
     'structure_msd.dat' index 2 u 1:3:4 w filledcurves fs transparent solid 0.2 noborder lc rgb '#2ca02c' notitle, \
     'structure_msd.dat' index 2 u 1:2 w lines lw 2 lc rgb '#2ca02c' t 'φ = 0.465 (4 seeds)'
unset logscale
set logscale x
set format y '%g'
set key top left
set title '(b) non-Gaussian parameter'
set ylabel 'α_2'
plot 'structure_msd.dat' index 0 u 1:6:7 w filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, \
     'structure_msd.dat' index 0 u 1:5 w lines lw 2 lc rgb '#1f77b4' t 'φ = 0.4 (4 seeds)', \
     'structure_msd.dat' index 1 u 1:6:7 w filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, \
     'structure_msd.dat' index 1 u 1:5 w lines lw 2 lc rgb '#d62728' t 'φ = 0.43 (4 seeds)', \
     'structure_msd.dat' index 2 u 1:6:7 w filledcurves fs transparent solid 0.2 noborder lc rgb '#2ca02c' notitle, \
     'structure_msd.dat' index 2 u 1:5 w lines lw 2 lc rgb '#2ca02c' t 'φ = 0.465 (4 seeds)'
set title '(c) self-intermediate scattering'
set ylabel 'F_s(2π/R_1, t)'
set key bottom left
plot 'structure_msd.dat' index 0 u 1:9:10 w filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, \
     'structure_msd.dat' index 0 u 1:8 w lines lw 2 lc rgb '#1f77b4' t 'φ = 0.4 (4 seeds)', \
     'structure_msd.dat' index 1 u 1:9:10 w filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, \
     'structure_msd.dat' index 1 u 1:8 w lines lw 2 lc rgb '#d62728' t 'φ = 0.43 (4 seeds)', \
     'structure_msd.dat' index 2 u 1:9:10 w filledcurves fs transparent solid 0.2 noborder lc rgb '#2ca02c' notitle, \
     'structure_msd.dat' index 2 u 1:8 w lines lw 2 lc rgb '#2ca02c' t 'φ = 0.465 (4 seeds)'
unset logscale
set format x '%g'
set title '(d) solid-like fraction (ten Wolde, Q_6)'
set ylabel 'solid-like fraction'
set key top left
plot 'structure_crystal.dat' index 0 u 1:3:4 w filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, \
     'structure_crystal.dat' index 0 u 1:2 w lines lw 2 lc rgb '#1f77b4' t 'φ = 0.4 (4 seeds)', \
     'structure_crystal.dat' index 1 u 1:3:4 w filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, \
     'structure_crystal.dat' index 1 u 1:2 w lines lw 2 lc rgb '#d62728' t 'φ = 0.43 (4 seeds)', \
     'structure_crystal.dat' index 2 u 1:3:4 w filledcurves fs transparent solid 0.2 noborder lc rgb '#2ca02c' notitle, \
     'structure_crystal.dat' index 2 u 1:2 w lines lw 2 lc rgb '#2ca02c' t 'φ = 0.465 (4 seeds)'
unset multiplot
