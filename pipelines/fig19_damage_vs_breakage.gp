# Paper Fig. 19: damage ratio (bonds, Eq. 17) against breakage ratio (mass, §4.2.2) of the same
# impact case; above the diagonal the bond count overstates the mass lost (the paper's finding).
width = 900; height = 800
load style
set title "Damage ratio against breakage ratio, every case"
set xlabel "Breakage ratio"
set ylabel "Damage ratio D_r"
set xrange [0:*]
set yrange [0:*]
set size ratio -1
set key bottom right
plot x with lines dt 2 lw 1.5 lc rgb "#888888" title "damage = breakage", \
     for [i=1:words(labels)] data index (i-1) using 1:2 with points pt mark(i) ps 2 \
     lc rgb colour(i) title sprintf("θ = %s°", word(labels, i))
