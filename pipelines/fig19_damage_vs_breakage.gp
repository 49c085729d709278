# Paper Fig. 19: damage ratio (bonds, Eq. 17) against breakage ratio (mass, §4.2.2) of the same
# impact case; above the diagonal the bond count overstates the mass lost (the paper's finding).
# Blocks 0 … n−1 (one per angle): breakage mean, damage mean, velocity, breakage low, high, damage
# low, high (95 % intervals over the seeds); blocks n … 2n−1: each seed's breakage, damage.
width = 900; height = 800
load style
n = words(labels)
set title "Damage ratio against breakage ratio, every case" . (errorbars ? "\n{/*0.75 " . note . "}" : "")
set xlabel "Breakage ratio"
set ylabel "Damage ratio D_r"
set xrange [0:*]
set yrange [0:*]
set size ratio -1
set key bottom right
if (errorbars) {
  plot x with lines dt 2 lw 1.5 lc rgb "#888888" title "damage = breakage", \
       for [i=1:n] data index (n+i-1) using 1:2 with points pt 7 ps 0.5 lc rgb "#aaaaaa" notitle, \
       for [i=1:n] data index (i-1) using 1:2:4:5:6:7 with xyerrorbars pt mark(i) ps 2 \
       lc rgb colour(i) title sprintf("θ = %s°", word(labels, i))
} else {
  plot x with lines dt 2 lw 1.5 lc rgb "#888888" title "damage = breakage", \
       for [i=1:n] data index (i-1) using 1:2 with points pt mark(i) ps 2 \
       lc rgb colour(i) title sprintf("θ = %s°", word(labels, i))
}
