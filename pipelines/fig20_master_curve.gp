# Paper Fig. 20: the breakage master curve: breakage ratio against the equivalent velocity v_eq of
# Eq. 25 for every impact angle, with the Vogel–Peukert curve of Eq. 26 fitted on every run
# (pipelines/ensemble.py). Blocks 0 … n−1 (one per angle of $angles): v_eq (m/s), mean breakage
# ratio, low and high end of its 95 % interval over the seeds; block n: the curve, v_eq, P, and the
# 2.5–97.5 % band over the seed bootstrap (band = 1); blocks n+1 … 2n: each seed's run. fitted = 0:
# no master curve ($reason says why); the x axis is then the impact velocity.
width = 1100; height = 760
load style
n = words(angles)
set title (fitted ? "Breakage master curve: Vogel–Peukert (Eq. 26) of the equivalent velocity (Eq. 25)" \
                  : "Breakage ratio against impact velocity: no master curve") \
          . (errorbars ? "\n{/*0.75 " . note . "}" : "")
set xlabel (fitted ? "Equivalent velocity v_{eq} (m/s)" : "Impact velocity v (m/s)")
set ylabel "Breakage ratio"
set key top left
set xrange [0:x_max]
set yrange [-0.05:1.05]
if (fitted && v_threshold > 0.5) {
  set arrow 1 from v_threshold, graph 0 to v_threshold, graph 1 nohead dashtype 2 lc rgb "#888888"
  set label 1 sprintf("v_{th} = %.1f m/s", v_threshold) at v_threshold, graph 0.15 rotate by 90 offset -1.6, 0 left tc rgb "#555555"
}
if (fitted) {
  set label 2 fit_text at graph 0.97, graph 0.42 right front
} else {
  set label 2 reason at graph 0.5, graph 0.55 center front noenhanced tc rgb "#b00000"
}
if (fitted && errorbars) {
  plot data index n using 1:3:4 with filledcurves fc rgb "#cccccc" fs solid 0.5 noborder title "95 % band (seeds)", \
       data index n using 1:2 with lines lw 2.5 lc rgb "black" title "fitted curve", \
       for [i=1:n] data index (n+i) using 1:2 with points pt 7 ps 0.5 lc rgb "#999999" notitle, \
       for [i=1:n] data index (i-1) using 1:2:3:4 with yerrorbars pt mark(i) ps 2 lw 1.5 \
           lc rgb colour(i) title sprintf("θ = %s°", word(angles, i))
}
if (fitted && !errorbars) {
  plot data index n using 1:2 with lines lw 2.5 lc rgb "black" title "fitted curve", \
       for [i=1:n] data index (i-1) using 1:2 with points pt mark(i) ps 2 \
           lc rgb colour(i) title sprintf("θ = %s°", word(angles, i))
}
if (!fitted && errorbars) {
  plot for [i=1:n] data index (n+i) using 1:2 with points pt 7 ps 0.5 lc rgb "#999999" notitle, \
       for [i=1:n] data index (i-1) using 1:2:3:4 with yerrorlines pt mark(i) ps 2 lw 1.5 \
           lc rgb colour(i) title sprintf("θ = %s°", word(angles, i))
}
if (!fitted && !errorbars) {
  plot for [i=1:n] data index (i-1) using 1:2 with linespoints pt mark(i) ps 2 lw 1.5 \
           lc rgb colour(i) title sprintf("θ = %s°", word(angles, i))
}
