set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'velocity_distribution.png'
g(x) = exp(-x*x/2)/sqrt(2*pi)
set multiplot layout 1,2
set title '(a) velocity distribution'
set logscale y
set format y '10^{%T}'
set xlabel 'c = u_a / (T/m)^{1/2}'
set ylabel 'P(c)'
set key bottom center font ',9'
set xrange [-5:5]
plot exp(-x*x/2)/sqrt(2*pi) w l lw 2 lc rgb '#000000' t 'Gaussian', \
     'velocity_distribution.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' t 'phi 0.3, xi 0.25: a_2 = -0.010 +- 0.006', \
     'velocity_distribution.dat' index 1 u 1:2:3 w yerrorbars pt 7 ps 0.6 lc rgb '#d62728' t 'phi 0.3, xi 0.5: a_2 = -0.008 +- 0.003', \
     'velocity_distribution.dat' index 2 u 1:2:3 w yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' t 'phi 0.3, xi 1: a_2 = -0.023 +- 0.007', \
     'velocity_distribution.dat' index 3 u 1:2:3 w yerrorbars pt 7 ps 0.6 lc rgb '#9467bd' t 'phi 0.3, xi 2: a_2 = -0.015 +- 0.003', \
     'velocity_distribution.dat' index 4 u 1:2:3 w yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' t 'phi 0.3, xi 4: a_2 = -0.027 +- 0.006'
set title '(b) relative deviation from the Gaussian'
unset logscale y
set format y '%g'
unset key
set ylabel 'P(c) / Gaussian - 1'
set xrange [-4:4]
set yrange [-0.5:0.5]
plot 0 w l lw 2 lc rgb '#000000' notitle, \
     'velocity_distribution.dat' index 0 u 1:($2/g($1) - 1):($3/g($1)) w yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' notitle, \
     'velocity_distribution.dat' index 1 u 1:($2/g($1) - 1):($3/g($1)) w yerrorbars pt 7 ps 0.6 lc rgb '#d62728' notitle, \
     'velocity_distribution.dat' index 2 u 1:($2/g($1) - 1):($3/g($1)) w yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' notitle, \
     'velocity_distribution.dat' index 3 u 1:($2/g($1) - 1):($3/g($1)) w yerrorbars pt 7 ps 0.6 lc rgb '#9467bd' notitle, \
     'velocity_distribution.dat' index 4 u 1:($2/g($1) - 1):($3/g($1)) w yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' notitle
unset multiplot
