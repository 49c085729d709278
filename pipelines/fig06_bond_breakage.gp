# Paper Figs 6–7: bond breakage in the mid-plane slice of the normal impacts at the slowest and the
# fastest speed of the sweep (one row each, $labels), at $panels times evenly spaced in (0, end time].
# The slice's spheres and bonds sit at their t = 0 positions (x–z plane); a bond is orange once
# its break_time <= t. Blocks per row: the spheres (x z r, mm), then one block of bonds per panel
# (x1 z1 dx dz broken).
width = 450 * panels; height = 60 + 430 * rows
load style
set multiplot layout rows, panels title sprintf("Bonds of the mid-plane slice at t = 0 positions, θ = %s°: intact (grey), broken by t (orange)", angles)
set size ratio -1
set xrange [x_min:x_max]
set yrange [z_min:z_max]
set xlabel "x (mm)"
set ylabel "z (mm)"
set style fill solid 0.15
unset key
do for [row = 1:rows] {
  do for [k = 1:panels] {
    set title panel_title[(row - 1) * panels + k] font ",13"
    base = (row - 1) * (panels + 1)
    plot data index base using 1:2:3 with circles lc rgb "#d0d0d0", \
         data index (base + k) using 1:2:3:4:($5 > 0.5 ? 0xd95f02 : 0x999999) with vectors nohead lw 1.2 lc rgb variable
  }
}
unset multiplot
