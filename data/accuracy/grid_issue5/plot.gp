set terminal pngcairo size 1260,680 font ',9'
set output 'data/accuracy/grid_issue5/accuracy.png'
set multiplot layout 2,3 title 'IntruderMD: error against cost (dt x skin grid; red = Pareto front; bars = statistical error; label dt/skin)'
set logscale xy
set xlabel 'wall s per seed per unit time (1 core)'
set ylabel 'error'
set key off
set format y '%.0e'
set title 'energy drift phi0.3'
plot 'data/accuracy/grid_issue5/plot_energy_drift_phi0.3.dat' u 1:2:(($2-$6)>$2/50?($2-$6):$2/50):($2+$6) w yerrorbars pt 6 ps 1 lc rgb 'gray50', '< awk "\$5==1" data/accuracy/grid_issue5/plot_energy_drift_phi0.3.dat' u 1:2 w lp pt 7 ps 1.2 lc rgb 'red', 'data/accuracy/grid_issue5/plot_energy_drift_phi0.3.dat' u 1:2:(sprintf('%g/%g',$3,$4)) w labels font ',6' offset 0,0.7
set title 'energy drift phi0.45'
plot 'data/accuracy/grid_issue5/plot_energy_drift_phi0.45.dat' u 1:2:(($2-$6)>$2/50?($2-$6):$2/50):($2+$6) w yerrorbars pt 6 ps 1 lc rgb 'gray50', '< awk "\$5==1" data/accuracy/grid_issue5/plot_energy_drift_phi0.45.dat' u 1:2 w lp pt 7 ps 1.2 lc rgb 'red', 'data/accuracy/grid_issue5/plot_energy_drift_phi0.45.dat' u 1:2:(sprintf('%g/%g',$3,$4)) w labels font ',6' offset 0,0.7
set title 'T s phi0.3'
plot 'data/accuracy/grid_issue5/plot_T_s_phi0.3.dat' u 1:2:(($2-$6)>$2/50?($2-$6):$2/50):($2+$6) w yerrorbars pt 6 ps 1 lc rgb 'gray50', '< awk "\$5==1" data/accuracy/grid_issue5/plot_T_s_phi0.3.dat' u 1:2 w lp pt 7 ps 1.2 lc rgb 'red', 'data/accuracy/grid_issue5/plot_T_s_phi0.3.dat' u 1:2:(sprintf('%g/%g',$3,$4)) w labels font ',6' offset 0,0.7
set title 'T s phi0.45'
plot 'data/accuracy/grid_issue5/plot_T_s_phi0.45.dat' u 1:2:(($2-$6)>$2/50?($2-$6):$2/50):($2+$6) w yerrorbars pt 6 ps 1 lc rgb 'gray50', '< awk "\$5==1" data/accuracy/grid_issue5/plot_T_s_phi0.45.dat' u 1:2 w lp pt 7 ps 1.2 lc rgb 'red', 'data/accuracy/grid_issue5/plot_T_s_phi0.45.dat' u 1:2:(sprintf('%g/%g',$3,$4)) w labels font ',6' offset 0,0.7
set title 'V s F10 phi0.3'
plot 'data/accuracy/grid_issue5/plot_V_s_F10_phi0.3.dat' u 1:2:(($2-$6)>$2/50?($2-$6):$2/50):($2+$6) w yerrorbars pt 6 ps 1 lc rgb 'gray50', '< awk "\$5==1" data/accuracy/grid_issue5/plot_V_s_F10_phi0.3.dat' u 1:2 w lp pt 7 ps 1.2 lc rgb 'red', 'data/accuracy/grid_issue5/plot_V_s_F10_phi0.3.dat' u 1:2:(sprintf('%g/%g',$3,$4)) w labels font ',6' offset 0,0.7
set title 'V s F1000 phi0.3'
plot 'data/accuracy/grid_issue5/plot_V_s_F1000_phi0.3.dat' u 1:2:(($2-$6)>$2/50?($2-$6):$2/50):($2+$6) w yerrorbars pt 6 ps 1 lc rgb 'gray50', '< awk "\$5==1" data/accuracy/grid_issue5/plot_V_s_F1000_phi0.3.dat' u 1:2 w lp pt 7 ps 1.2 lc rgb 'red', 'data/accuracy/grid_issue5/plot_V_s_F1000_phi0.3.dat' u 1:2:(sprintf('%g/%g',$3,$4)) w labels font ',6' offset 0,0.7
unset multiplot
