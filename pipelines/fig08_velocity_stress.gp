# Paper Figs 8–11: particle velocity and bond stress at each impact angle of the fastest speed
# ($speed m/s), one row per angle ($labels, 90° first). Left: the mid-plane slice at its final
# positions coloured by |v| (x z r speed, mm and m/s). Right: the slice's bonds at their t = 0
# midpoints, intact ones coloured by stress/strength (x z ratio), broken ones grey (x z).
width = 1400; height = 60 + 420 * rows
load style
set multiplot layout rows, 2 title sprintf("Particle speed and bond stress ratio, mid-plane slice, v = %s m/s", speed)
set size ratio -1
set xlabel "x (mm)"
set ylabel "z (mm)"
set style fill solid 1.0 noborder
unset key
set palette defined (0 "#313695", 0.25 "#74add1", 0.5 "#ffffbf", 0.75 "#f46d43", 1 "#a50026")
do for [row = 1:rows] {
  base = (row - 1) * 3
  set title sprintf("θ = %s°: particle speed at the end", word(labels, row)) font ",13"
  set cbrange [0:speed_max]
  set cblabel "|v| (m/s)"
  plot data index base using 1:2:3:4 with circles lc palette
  set title sprintf("θ = %s°: bonds at t = 0 (%s intact coloured, %s broken grey)", word(labels, row), \
      word(n_intact, row), word(n_broken, row)) font ",13"
  set cbrange [0:1]
  set cblabel "stress / strength"
  if (word(n_intact, row) + 0 > 0 && word(n_broken, row) + 0 > 0) {
    plot data index (base + 2) using 1:2 with points pt 7 ps 0.35 lc rgb "#bbbbbb", \
         data index (base + 1) using 1:2:3 with points pt 7 ps 0.5 lc palette
  } else { if (word(n_intact, row) + 0 > 0) {
    plot data index (base + 1) using 1:2:3 with points pt 7 ps 0.5 lc palette
  } else {
    plot data index (base + 2) using 1:2 with points pt 7 ps 0.35 lc rgb "#bbbbbb"
  } }
}
unset multiplot
