# Paper Fig. 5: cumulative broken bonds by failure mode (Eqs. 9–13) against time for the normal
# impacts, (a) tension, (b) compression and shear; one line per impact velocity ($labels).
# Columns: time (ms), broken in tension, compression, shear.
width = 1500; height = 650
load style
set multiplot layout 1, 2 title sprintf("Broken bonds by failure mode, impacts at θ = %s°", angles)
set xlabel "Time after first contact (ms)"
set ylabel "Broken bonds (cumulative)"
set xrange [0:*]
set yrange [0:*]
set key top left
set title "(a) tension"
plot for [i=1:words(labels)] data index (i-1) using 1:2 with lines lw 2.5 lc rgb colour(i) \
     title sprintf("v = %s m/s", word(labels, i))
set title "(b) compression (solid) and shear (dashed)"
plot for [i=1:words(labels)] data index (i-1) using 1:3 with lines lw 2.5 lc rgb colour(i) \
     title sprintf("v = %s m/s", word(labels, i)), \
     for [i=1:words(labels)] data index (i-1) using 1:4 with lines lw 2.5 dt 2 lc rgb colour(i) notitle
unset multiplot
