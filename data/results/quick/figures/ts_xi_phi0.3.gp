set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'ts_xi_phi0.3.png'
set title 'phi = 0.3, no intruder, box 20 x 20 x 20: heated grain temperature'
set logscale xy
set xlabel '{/Symbol x}'
set ylabel 'T_s  (u / k_B)'
set xrange [0.1666666667:6]
plot 'ts_xi_phi0.3.dat' u 1:2:3 w yerrorbars pt 7 ps 1.3 lc rgb '#1f77b4' t 'measured', \
     0.7830402205*x**1.428846434 w l lw 2 lc rgb '#d62728' t 'fit: {/Symbol b} = 1.429 +- 0.000 (scatter-scaled +- 0.008)', \
     0.7830402205*x**(4.0/3) w l dt 2 lw 2 lc rgb '#000000' t 'the paper: {/Symbol x}^{4/3} (through the fit at {/Symbol x} = 1)'
