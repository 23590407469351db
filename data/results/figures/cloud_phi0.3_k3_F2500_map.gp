# cloud_phi0.3_k3_F2500_map: the cloud in the intruder's frame: packing fraction and granular temperature over (x, r)
# gnuplot cloud_phi0.3_k3_F2500_map.gp writes cloud_phi0.3_k3_F2500_map.png; gnuplot -e "fmt='svg'" cloud_phi0.3_k3_F2500_map.gp writes cloud_phi0.3_k3_F2500_map.svg
if (!exists("fmt")) fmt = 'png'
if (!exists("out")) out = 'cloud_phi0.3_k3_F2500_map.'.fmt
set encoding utf8
if (fmt eq 'svg') {
  set terminal svg size 1000,900 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
} else {
  set terminal pngcairo size 1000,900 enhanced font 'DejaVu Sans,12'
}
set output out
set key box opaque
set grid back lc rgb '#dddddd'
set multiplot layout 2,1 title 'φ = 0.3, k = 3, F = 2500, box 70 × 30 × 30, 4 seeds (gaussian)'
set view map
set size ratio 0.25
set ylabel 'r  (R_1, stretched 2.45×)'
set xlabel 'x - x_{int}  (R_1, + ahead)'
set pm3d corners2color c1
set title 'packing fraction φ'
splot 'cloud_phi0.3_k3_F2500_map.dat' u 1:2:3 w pm3d notitle
set title 'granular temperature T  (u / k_B)'
splot 'cloud_phi0.3_k3_F2500_map.dat' u 1:2:4 w pm3d notitle
unset multiplot
