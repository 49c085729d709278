# Shared look of the pipeline's figures (pipelines/figures.py sets fmt, out, data, style and the
# figure's variables; each figure sets width and height, then loads this file).
set encoding utf8
if (fmt eq "png") {
  set terminal pngcairo size width, height enhanced font "DejaVu Sans,15" linewidth 1.5
} else {
  set terminal svg size width, height enhanced font "DejaVu Sans,15" linewidth 1.5 background "white"
}
set output out
set grid lc rgb "#dddddd"
set key box opaque spacing 1.15
array colours[8] = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#666666"]
array marks[8] = [7, 5, 9, 11, 13, 15, 4, 6]
colour(i) = colours[(i - 1) % 8 + 1]
mark(i) = marks[(i - 1) % 8 + 1]
