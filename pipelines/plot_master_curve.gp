# The breakage master curve (Wang, Ge & Chen 2022, Fig. 20): breakage ratio against the
# equivalent velocity v_eq of Eq. 25 for every impact angle, with the fitted Vogel–Peukert curve of
# Eq. 26. `fit-master-curve --plot FILE.png` embeds this file and defines, before it runs:
#   out          the file to write (PNG, or SVG when fmt = 'svg')
#   angles       the impact angles, one word each, in the order of the blocks of $cases ("90 75 60")
#   fit_text     the fitted parameters, one line each ("\n" separated)
#   v_threshold  √(2 W_min), m/s
#   $cases       one block per angle (blocks separated by two blank lines): v_eq (m/s), breakage ratio
#   $curve       the fitted curve: v_eq (m/s), P
set encoding utf8
# fmt ('png' or 'svg') is set by fit-master-curve from the output file's extension.
if (exists("fmt") && fmt eq "svg") {
  set terminal svg size 1100,760 enhanced font "DejaVu Sans,16" linewidth 1.5 background rgb "white"
} else {
  set terminal pngcairo size 1100,760 enhanced font "DejaVu Sans,16" linewidth 1.5
}
set output out
set title "Breakage master curve: Vogel–Peukert (Eq. 26) of the equivalent velocity (Eq. 25)"
set xlabel "Equivalent velocity v_{eq} (m/s)"
set ylabel "Breakage ratio"
set grid lc rgb "#dddddd"
set key top left box opaque spacing 1.2
set xrange [0:*]
set yrange [-0.05:1.05]
# The threshold line and its label; at v_th ≈ 0 (W_min ≤ 0) the label would sit on the y axis.
if (v_threshold > 0.5) {
  set arrow 1 from v_threshold, graph 0 to v_threshold, graph 1 nohead dashtype 2 lc rgb "#888888"
  set label 1 sprintf("v_{th} = %.1f m/s", v_threshold) at v_threshold, graph 0.15 rotate by 90 offset -1.6, 0 left tc rgb "#555555"
}
set label 2 fit_text at graph 0.97, graph 0.42 right front
array marks[6] = [7, 5, 9, 11, 13, 15]
array colours[6] = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]
plot $curve using 1:2 with lines lw 2.5 lc rgb "black" title "fitted curve", \
     for [i=1:words(angles)] $cases index (i-1) using 1:2 with points pt marks[(i-1)%6+1] ps 2 \
         lc rgb colours[(i-1)%6+1] title sprintf("θ = %s°", word(angles, i))
