# Paper Fig. 17: cumulative mass fraction undersize against the fragment size D2/l0 (Eq. 18),
# one panel per impact angle ($panels), one curve per velocity; the dashed line is the debris cut
# below which fragments count into the breakage ratio; x_min: the smallest fragment / 1.5. Blocks panel_first[p] ..
# panel_first[p] + panel_count[p] − 1 belong to panel p; $block_labels holds their velocities.
n = words(panels)
cols = (n < 3) ? n : 3
rows = int(ceil(n / real(cols)))
width = 650 * cols; height = 560 * rows + 60
load style
set multiplot layout rows, cols title "Size distribution of the fragments"
set logscale xy
set xrange [x_min:1.2]
set yrange [*:1.2]
set format y "10^{%L}"
set xlabel "Fragment size D_2 / l_0"
set ylabel "Cumulative mass fraction"
set key bottom right spacing 1.0
set xtics add ("0.2" 0.2, "0.5" 0.5)
set arrow 1 from debris_cut, graph 0 to debris_cut, graph 1 nohead dt 2 lw 1.5 lc rgb "#888888"
set label 1 "debris cut" at debris_cut, graph 0.3 center rotate by 90 offset -0.9, 0 tc rgb "#555555"
do for [p=1:n] {
  set title sprintf("θ = %s°", word(panels, p))
  first = int(word(panel_first, p))
  count = int(word(panel_count, p))
  plot for [k=0:count-1] data index (first + k) using 1:2 with steps lw 2 lc rgb colour(k + 1) \
       title sprintf("v = %s m/s", word(block_labels, first + k + 1))
}
unset multiplot
