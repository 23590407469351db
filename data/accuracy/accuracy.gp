set terminal pngcairo size 1380,1320 font ',9'
set output 'data/accuracy/accuracy.png'
set multiplot layout 4,3 title "IntruderMD accuracy study: paired seeds, 95% intervals\nfilled point: resolved; bar alone: a bound; open square: the default dt = 0.0005, guard 2"
set logscale x
set xrange [0.0001:0.0013]
set xtics ('1.25' 0.000125, '2.5' 0.00025, '5' 0.0005, '10' 0.001)
set xlabel 'dt (10^{-4})'
set key top left font ',8' spacing 0.9
set grid ytics
set title 'V_s against the smallest dt, phi = 0.1'
set ylabel 'V_s error (%)'
unset logscale y
plot 'data/accuracy/accuracy_V_s_phi0.1.dat' index 0 u 1:2:3 w yerrorbars ps 0 lc 1 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 0 u 1:2 w lines lc 1 title 'F = 20, guard 0', \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 0 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 1 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 1 u 1:2:3 w yerrorbars ps 0 lc 2 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 1 u 1:2 w lines lc 2 title 'F = 20, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 1 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 2 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 2 u 1:2:3 w yerrorbars ps 0 lc 3 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 2 u 1:2 w lines lc 3 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 2 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 3 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 3 u 1:2:3 w yerrorbars ps 0 lc 4 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 3 u 1:2 w lines lc 4 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.1.dat' index 3 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 4 notitle, \
     'data/accuracy/accuracy_V_s_phi0.1.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'V_s against the smallest dt, phi = 0.3'
set ylabel 'V_s error (%)'
unset logscale y
plot 'data/accuracy/accuracy_V_s_phi0.3.dat' index 0 u 1:2:3 w yerrorbars ps 0 lc 1 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 0 u 1:2 w lines lc 1 title 'F = 20, guard 0', \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 0 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 1 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 1 u 1:2:3 w yerrorbars ps 0 lc 2 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 1 u 1:2 w lines lc 2 title 'F = 20, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 1 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 2 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 2 u 1:2:3 w yerrorbars ps 0 lc 3 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 2 u 1:2 w lines lc 3 title 'F = 500, guard 0', \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 2 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 3 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 3 u 1:2:3 w yerrorbars ps 0 lc 4 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 3 u 1:2 w lines lc 4 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 3 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 4 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 4 u 1:2:3 w yerrorbars ps 0 lc 5 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 4 u 1:2 w lines lc 5 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.3.dat' index 4 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 5 notitle, \
     'data/accuracy/accuracy_V_s_phi0.3.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'V_s against the smallest dt, phi = 0.465'
set ylabel 'V_s error (%)'
unset logscale y
plot 'data/accuracy/accuracy_V_s_phi0.465.dat' index 0 u 1:2:3 w yerrorbars ps 0 lc 1 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 0 u 1:2 w lines lc 1 title 'F = 100, guard 0', \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 0 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 1 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 1 u 1:2:3 w yerrorbars ps 0 lc 2 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 1 u 1:2 w lines lc 2 title 'F = 100, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 1 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 2 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 2 u 1:2:3 w yerrorbars ps 0 lc 3 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 2 u 1:2 w lines lc 3 title 'F = 500, guard 0', \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 2 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 3 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 3 u 1:2:3 w yerrorbars ps 0 lc 4 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 3 u 1:2 w lines lc 4 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 3 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 4 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 4 u 1:2:3 w yerrorbars ps 0 lc 5 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 4 u 1:2 w lines lc 5 title 'F = 2500, guard 0', \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 4 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 5 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 5 u 1:2:3 w yerrorbars ps 0 lc 6 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 5 u 1:2 w lines lc 6 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_V_s_phi0.465.dat' index 5 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 6 notitle, \
     'data/accuracy/accuracy_V_s_phi0.465.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'T_s against the smallest dt, phi = 0.1'
set ylabel 'T_s error (%)'
unset logscale y
plot 'data/accuracy/accuracy_T_s_phi0.1.dat' index 0 u 1:2:3 w yerrorbars ps 0 lc 1 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 0 u 1:2 w lines lc 1 title 'F = 20, guard 0', \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 0 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 1 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 1 u 1:2:3 w yerrorbars ps 0 lc 2 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 1 u 1:2 w lines lc 2 title 'F = 20, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 1 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 2 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 2 u 1:2:3 w yerrorbars ps 0 lc 3 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 2 u 1:2 w lines lc 3 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 2 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 3 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 3 u 1:2:3 w yerrorbars ps 0 lc 4 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 3 u 1:2 w lines lc 4 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.1.dat' index 3 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 4 notitle, \
     'data/accuracy/accuracy_T_s_phi0.1.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'T_s against the smallest dt, phi = 0.3'
set ylabel 'T_s error (%)'
unset logscale y
plot 'data/accuracy/accuracy_T_s_phi0.3.dat' index 0 u 1:2:3 w yerrorbars ps 0 lc 1 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 0 u 1:2 w lines lc 1 title 'F = 20, guard 0', \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 0 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 1 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 1 u 1:2:3 w yerrorbars ps 0 lc 2 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 1 u 1:2 w lines lc 2 title 'F = 20, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 1 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 2 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 2 u 1:2:3 w yerrorbars ps 0 lc 3 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 2 u 1:2 w lines lc 3 title 'F = 500, guard 0', \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 2 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 3 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 3 u 1:2:3 w yerrorbars ps 0 lc 4 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 3 u 1:2 w lines lc 4 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 3 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 4 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 4 u 1:2:3 w yerrorbars ps 0 lc 5 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 4 u 1:2 w lines lc 5 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.3.dat' index 4 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 5 notitle, \
     'data/accuracy/accuracy_T_s_phi0.3.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'T_s against the smallest dt, phi = 0.465'
set ylabel 'T_s error (%)'
unset logscale y
plot 'data/accuracy/accuracy_T_s_phi0.465.dat' index 0 u 1:2:3 w yerrorbars ps 0 lc 1 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 0 u 1:2 w lines lc 1 title 'F = 100, guard 0', \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 0 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 1 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 1 u 1:2:3 w yerrorbars ps 0 lc 2 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 1 u 1:2 w lines lc 2 title 'F = 100, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 1 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 2 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 2 u 1:2:3 w yerrorbars ps 0 lc 3 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 2 u 1:2 w lines lc 3 title 'F = 500, guard 0', \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 2 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 3 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 3 u 1:2:3 w yerrorbars ps 0 lc 4 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 3 u 1:2 w lines lc 4 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 3 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 4 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 4 u 1:2:3 w yerrorbars ps 0 lc 5 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 4 u 1:2 w lines lc 5 title 'F = 2500, guard 0', \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 4 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 5 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 5 u 1:2:3 w yerrorbars ps 0 lc 6 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 5 u 1:2 w lines lc 6 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_T_s_phi0.465.dat' index 5 u 1:($5 == 1 ? $2 : 1/0) w p pt 7 ps 0.8 lc 6 notitle, \
     'data/accuracy/accuracy_T_s_phi0.465.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'cost per unit time, phi = 0.1'
set ylabel 'cost relative to the default (measured, steps)'
unset logscale y
set logscale y
plot 'data/accuracy/accuracy_cost_phi0.1.dat' index 0 u 1:2 w linespoints pt 1 lc 1 title 'F = 20, guard 0', \
     'data/accuracy/accuracy_cost_phi0.1.dat' index 1 u 1:2 w linespoints pt 2 lc 2 title 'F = 20, guard 2', \
     'data/accuracy/accuracy_cost_phi0.1.dat' index 2 u 1:2 w linespoints pt 3 lc 3 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_cost_phi0.1.dat' index 3 u 1:2 w linespoints pt 4 lc 4 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_cost_phi0.1.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'cost per unit time, phi = 0.3'
set ylabel 'cost relative to the default (measured, steps)'
unset logscale y
set logscale y
plot 'data/accuracy/accuracy_cost_phi0.3.dat' index 0 u 1:2 w linespoints pt 1 lc 1 title 'F = 20, guard 0', \
     'data/accuracy/accuracy_cost_phi0.3.dat' index 1 u 1:2 w linespoints pt 2 lc 2 title 'F = 20, guard 2', \
     'data/accuracy/accuracy_cost_phi0.3.dat' index 2 u 1:2 w linespoints pt 3 lc 3 title 'F = 500, guard 0', \
     'data/accuracy/accuracy_cost_phi0.3.dat' index 3 u 1:2 w linespoints pt 4 lc 4 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_cost_phi0.3.dat' index 4 u 1:2 w linespoints pt 5 lc 5 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_cost_phi0.3.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'cost per unit time, phi = 0.465'
set ylabel 'cost relative to the default (measured)'
unset logscale y
set logscale y
plot 'data/accuracy/accuracy_cost_phi0.465.dat' index 0 u 1:2 w linespoints pt 1 lc 1 title 'F = 100, guard 0', \
     'data/accuracy/accuracy_cost_phi0.465.dat' index 1 u 1:2 w linespoints pt 2 lc 2 title 'F = 100, guard 2', \
     'data/accuracy/accuracy_cost_phi0.465.dat' index 2 u 1:2 w linespoints pt 3 lc 3 title 'F = 500, guard 0', \
     'data/accuracy/accuracy_cost_phi0.465.dat' index 3 u 1:2 w linespoints pt 4 lc 4 title 'F = 500, guard 2', \
     'data/accuracy/accuracy_cost_phi0.465.dat' index 4 u 1:2 w linespoints pt 5 lc 5 title 'F = 2500, guard 0', \
     'data/accuracy/accuracy_cost_phi0.465.dat' index 5 u 1:2 w linespoints pt 6 lc 6 title 'F = 2500, guard 2', \
     'data/accuracy/accuracy_cost_phi0.465.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
set title 'elastic energy drift (mu = 0, xi = 0, F = 0)'
set ylabel '|dE/dt| per particle'
set logscale y
set format y '%.0e'
plot 'data/accuracy/accuracy_drift.dat' index 0 u 1:2 w linespoints pt 1 lc 1 title 'phi 0.3, guard 0', \
     'data/accuracy/accuracy_drift.dat' index 1 u 1:2 w linespoints pt 2 lc 2 title 'phi 0.3, guard 2', \
     'data/accuracy/accuracy_drift.dat' index 2 u 1:2 w linespoints pt 3 lc 3 title 'phi 0.465, guard 0', \
     'data/accuracy/accuracy_drift.dat' index 3 u 1:2 w linespoints pt 4 lc 4 title 'phi 0.465, guard 2', \
     'data/accuracy/accuracy_drift.dat' u ($4 == 1 ? $1 : 1/0):2 w p pt 4 ps 2.5 lc rgb 'black' notitle
unset multiplot
