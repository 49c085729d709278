#!/usr/bin/env bash
# plot.sh OUT.png LABEL=TABLE.tsv [LABEL=TABLE.tsv ...]: cost per bond-step and peak RSS per bond
# against the bond count, one line per table written by bench/scaling/run.py --tsv (e.g. before and
# after a change). The grey band is the target's ±20 % around the first table's median cost; the
# dashed line 1 KiB per bond (bench/README.md, "Scaling").
set -eu
if [ $# -lt 2 ]; then echo "plot.sh: error: usage: plot.sh OUT.png LABEL=TABLE.tsv..." >&2; exit 2; fi
out=$1; shift
plots_cost=""; plots_mem=""; i=0
colours=("#1b9e77" "#d95f02" "#7570b3" "#e7298a" "#66a61e" "#a6761d")
for arg in "$@"; do
  label=${arg%%=*}; table=${arg#*=}
  [ -r "$table" ] || { echo "plot.sh: error: $table: cannot read" >&2; exit 2; }
  c=${colours[$((i % 6))]}
  plots_cost+="'$table' using 1:3 with linespoints pt 7 ps 1.4 lw 2 lc rgb '$c' title '$label', "
  plots_mem+="'$table' using 1:4 with linespoints pt 7 ps 1.4 lw 2 lc rgb '$c' title '$label', "
  i=$((i + 1))
done
first=${1#*=}
median=$(awk '!/^#/ {print $3}' "$first" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}')
tmp="$out.tmp.$$.png"
gnuplot <<GP
set terminal pngcairo size 1400, 600 enhanced font "DejaVu Sans,14" linewidth 1.5
set output "$tmp"
set grid lc rgb "#dddddd"
set key box opaque top left
set logscale x
set format x "10^{%T}"
set xlabel "bonds"
set xrange [500:2e6]
set multiplot layout 1, 2
set title "simulate: CPU time per bond-step (one thread)"
set ylabel "ns per bond-step"
set yrange [0:*]
set offsets 0, 0, graph 0.25, 0
set key top left
m = $median
plot '+' using 1:(m*0.8):(m*1.2) with filledcurves lc rgb "#eeeeee" title "±20 % of the first median", \
     ${plots_cost%, }
set title "peak RSS per bond"
set ylabel "bytes per bond"
set logscale y
set offsets 0, 0, 0, 0
set key top right
set yrange [*:*]
plot ${plots_mem%, }, 1024 with lines dt 2 lc rgb "#666666" title "1 KiB"
unset multiplot
GP
mv "$tmp" "$out"
