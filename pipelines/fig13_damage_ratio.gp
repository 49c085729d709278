# Paper Fig. 13: the assembly's damage ratio D_r = broken / initial bonds (Eq. 17, §4.2.1) against
# the impact velocity, one line per impact angle. $labels: the angles, one per block of data.
width = 1000; height = 700
load style
set title "Damage ratio (Eq. 17) against impact velocity"
set xlabel "Impact velocity v (m/s)"
set ylabel "Damage ratio D_r"
set xrange [0:*]
set yrange [0:*]
set key top left
plot for [i=1:words(labels)] data index (i-1) using 1:2 with linespoints pt mark(i) ps 1.6 lw 2 \
     lc rgb colour(i) title sprintf("θ = %s°", word(labels, i))
