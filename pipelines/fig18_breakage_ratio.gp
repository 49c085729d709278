# Paper Fig. 18: the breakage ratio (mass of fragments with D2/l0 below the debris cut over the
# initial mass, §4.2.2) against the impact velocity, one line per impact angle.
width = 1000; height = 700
load style
set title "Breakage ratio against impact velocity"
set xlabel "Impact velocity v (m/s)"
set ylabel "Breakage ratio"
set xrange [0:*]
set yrange [0:*]
set key top left
plot for [i=1:words(labels)] data index (i-1) using 1:2 with linespoints pt mark(i) ps 1.6 lw 2 \
     lc rgb colour(i) title sprintf("θ = %s°", word(labels, i))
