# cloud_phi0.3_k3_F1000_axis: the cloud along the force axis: packing fraction and axial velocity ahead of and behind the intruder (mean and s.e. over seeds)
# gnuplot cloud_phi0.3_k3_F1000_axis.gp writes cloud_phi0.3_k3_F1000_axis.png; gnuplot -e "fmt='svg'" cloud_phi0.3_k3_F1000_axis.gp writes cloud_phi0.3_k3_F1000_axis.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'cloud_phi0.3_k3_F1000_axis.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1000,800 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1000,800 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 2,1 title 'φ = 0.3, k = 3, F = 1000, box 70 × 30 × 30, 4 seeds (gaussian)'
set xlabel 'x - x_{int}  (R_1, + ahead)'
set arrow 1 from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#888888'
set ylabel 'φ'
plot 'cloud_phi0.3_k3_F1000_axis.dat' u 1:2:3 w yerrorlines pt 7 ps 0.6 lc rgb '#1f77b4' t 'packing fraction nearest the axis'
set ylabel 'u_x  (grains'' COM frame)'
plot 'cloud_phi0.3_k3_F1000_axis.dat' u 1:4:5 w yerrorlines pt 7 ps 0.6 lc rgb '#d62728' t 'axial grain velocity nearest the axis'
unset multiplot
