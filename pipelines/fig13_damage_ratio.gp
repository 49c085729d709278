# Paper Fig. 13: the assembly's damage ratio D_r = broken / initial bonds (Eq. 17, §4.2.1) against
# the impact velocity, one line per impact angle. $labels: the angles. Blocks 0 … n−1 (one per
# angle): velocity, mean over the seeds, low and high end of its 95 % interval; blocks n … 2n−1:
# velocity, each seed's value. errorbars = 1 with several seeds (docs/workflow.md, "Seeds").
width = 1000; height = 700
load style
n = words(labels)
set title "Damage ratio (Eq. 17) against impact velocity" . (errorbars ? "\n{/*0.75 " . note . "}" : "")
set xlabel "Impact velocity v (m/s)"
set ylabel "Damage ratio D_r"
set xrange [0:*]
set yrange [0:*]
set key top left
if (errorbars) {
  plot for [i=1:n] data index (n+i-1) using 1:2 with points pt 7 ps 0.5 lc rgb "#aaaaaa" notitle, \
       for [i=1:n] data index (i-1) using 1:2:3:4 with yerrorlines pt mark(i) ps 1.6 lw 2 \
       lc rgb colour(i) title sprintf("θ = %s°", word(labels, i))
} else {
  plot for [i=1:n] data index (i-1) using 1:2 with linespoints pt mark(i) ps 1.6 lw 2 \
       lc rgb colour(i) title sprintf("θ = %s°", word(labels, i))
}
