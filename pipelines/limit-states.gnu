# SPDX-License-Identifier: GPL-3.0-or-later
# Limit states against confining pressure from extract-curves --summary (compression positive).
#   gnuplot -e "summary='limit-states.csv'; png_out='limit-states.png'; svg_out='limit-states.svg'" limit-states.gnu
if (!exists("summary")) summary = "limit-states.csv"
if (!exists("png_out")) png_out = "limit-states.png"
if (!exists("svg_out")) svg_out = "limit-states.svg"
# A line under the title (where the micro-parameters come from), or none.
if (!exists("caption")) caption = ""
set encoding utf8
set datafile separator comma
set datafile columnheaders
# Compression tests only: hydrostatic tests have no deviatoric limit, tension is negative.
confinement(x) = (strcol("loading") eq "triaxial" || strcol("loading") eq "uniaxial_compression") \
                 ? column("confining_pressure_MPa") : NaN
# A test that ended before its limit state (limit_kind end_of_history) gives a lower bound of
# the strength only: an open symbol, not the filled one of a peak or plateau.
reached(x) = strcol("limit_kind") eq "end_of_history" ? NaN : column("q_limit_MPa")
lower_bound(x) = strcol("limit_kind") eq "end_of_history" ? column("q_limit_MPa") : NaN
do for [term = 1:2] {
  if (term == 1) {
    set terminal pngcairo size 900,640 enhanced font "Sans,11"
    set output png_out
  } else {
    set terminal svg size 900,640 dynamic enhanced font "Sans,11"
    set output svg_out
  }
  set key top left
  set grid
  set xlabel "confining pressure σ_c (MPa)"
  set ylabel "deviatoric stress q (MPa)"
  title = "Limit states against confinement (uniaxial and triaxial compression)"
  if (caption eq "") {
    set title title
  } else {
    set label 98 title at screen 0.5, screen 0.975 center font ",14"
    set label 99 caption at screen 0.5, screen 0.935 center noenhanced font ",9"
    set tmargin 5
  }
  plot summary using (confinement(0)):"q_limit_MPa" smooth unique with lines lw 2 \
         lc rgb "#0072B2" notitle, \
       summary using (confinement(0)):(reached(0)) with points pt 7 ps 1.5 lc rgb "#0072B2" \
         title "limit state (peak or plateau)", \
       summary using (confinement(0)):(lower_bound(0)) with points pt 6 ps 1.5 lw 2 \
         lc rgb "#0072B2" title "lower bound (test ended before its limit state)", \
       summary using (confinement(0)):"q_transition_MPa" smooth unique with linespoints pt 5 \
         lw 2 dt 2 lc rgb "#D55E00" title "contractancy–dilatancy transition"
  set output
}
