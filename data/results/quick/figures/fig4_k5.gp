set terminal pngcairo size 1000,700 enhanced font ',12'
set encoding utf8
set key top left box opaque
set grid back lc rgb '#dddddd'
set output 'fig4_k5.png'
set multiplot layout 1,2
set logscale y
set xlabel '{/Symbol f}'
set ylabel '1/{/Symbol m}_m  (F per V)'
set title '(a) k = 5, box 30 x 15 x 15'
set xrange [0:*]
set samples 400
plot 'fig4_k5.dat' u 1:2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured', \
     (x < 0.4680132813 ? 3.869848315*(0.4680132813 - x)**(-1.521558977) : 1/0) w l lw 2 lc rgb '#d62728' t '{/Symbol f}_J = 0.468(32), {/Symbol g} = 1.52(30) free', \
     (x < 0.48 ? 3.635201237*(0.48 - x)**(-1.627858838) : 1/0) w l lw 2 dt 2 lc rgb '#2ca02c' t '{/Symbol f}_J = 0.48 fixed, {/Symbol g} = 1.63(9)'
set title '(b) against {/Symbol f}_J - {/Symbol f}, {/Symbol f}_J = 0.48'
set logscale xy
set xrange [*:*]
set xlabel '0.48 - {/Symbol f}'
plot 'fig4_k5.dat' u (0.48-$1):2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured', \
     3.635201237*x**(-1.627858838) w l lw 2 dt 2 lc rgb '#2ca02c' t 'fit, {/Symbol g} = 1.628', \
     3.635201237*x**(-1.75) w l lc rgb '#7f7f7f' t 'the paper: {/Symbol g} = 1.75'
unset multiplot
