# SPDX-License-Identifier: GPL-3.0-or-later
# The error of each result against its sweep's reference, over dem-run's wall time (log-log).
#   gnuplot -e "errors='errors.csv'; png_out='e.png'; svg_out='e.svg'" error-vs-time.gnu
if (!exists("errors")) errors = "errors.csv"
if (!exists("png_out")) png_out = "error-vs-time.png"
if (!exists("svg_out")) svg_out = "error-vs-time.svg"
set encoding utf8
set datafile separator comma
set datafile columnheaders
set datafile missing "nan"
tests = "uc tx200"
test_title(t) = t eq "uc" ? "uniaxial compression" : "triaxial, σ_c = 200 MPa"
quantities = "error_young error_poisson error_q_peak"
quantity_title(k) = k == 1 ? "Young's modulus E" : k == 2 ? "Poisson's ratio ν" : "peak deviatoric stress q"
sweeps = "spheres strain_rate time_step_safety"
sweep_title(s) = s eq "spheres" ? "(a) number of spheres" : s eq "strain_rate" ? "(b) strain rate" : "(c) time-step safety factor"
# 1e-4 stands for errors below it, so that identical results still show on the log scale.
pick(s, t, k) = (strcol("sweep") eq s && strcol("test") eq t && strcol("reference") eq "no") \
                ? (column(word(quantities, k)) < 1e-4 ? 1e-4 : column(word(quantities, k))) : NaN
do for [term = 1:2] {
  if (term == 1) {
    set terminal pngcairo size 1500,900 enhanced font "Sans,10"
    set output png_out
  } else {
    set terminal svg size 1500,900 dynamic enhanced font "Sans,10"
    set output svg_out
  }
  set multiplot layout 2,3 title "Error against run time, against each sweep's reference run (relative for E and q, absolute for ν)" font ",13"
  set logscale xy
  set grid
  set format y "%.0e"
  set yrange [5e-5:1]
  set xlabel "dem-run wall time (s)"
  set key bottom left font ",9"
  do for [it = 1:2] {
    t = word(tests, it)
    do for [k = 1:3] {
      set title test_title(t) . ": " . quantity_title(k)
      set ylabel (k == 2 ? "absolute error |ν − ν_{ref}|" : "relative error")
      plot for [is = 1:3] errors using "wall_time_s":(pick(word(sweeps, is), t, k)) \
             with linespoints lw 2 pt (is + 5) title sweep_title(word(sweeps, is)), \
           0.01 with lines dt 2 lc rgb "#888888" notitle, \
           0.02 with lines dt 2 lc rgb "#888888" notitle, \
           0.05 with lines dt 2 lc rgb "#888888" notitle
    }
  }
  unset multiplot
  set output
}
