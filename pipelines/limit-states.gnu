# Limit states against confining pressure from extract-curves --summary (compression positive).
#   gnuplot -e "summary='limit-states.csv'; output='limit-states.png'" limit-states.gnu
if (!exists("summary")) summary = "limit-states.csv"
if (!exists("output")) output = "limit-states.png"
set terminal pngcairo size 900,640 enhanced font "Sans,11"
set output output
set encoding utf8
set datafile separator comma
set datafile columnheaders
set key top left
set grid
set xlabel "confining pressure σ_c (MPa)"
set ylabel "deviatoric stress q (MPa)"
set title "Limit states against confinement (uniaxial and triaxial compression)"
# Compression tests only: hydrostatic tests have no deviatoric limit, tension is negative.
confinement(x) = (strcol("loading") eq "triaxial" || strcol("loading") eq "uniaxial_compression") \
                 ? column("confining_pressure_MPa") : NaN
plot summary using (confinement(0)):"q_limit_MPa" smooth unique with linespoints pt 7 lw 2 \
       title "limit state (peak or plateau)", \
     summary using (confinement(0)):"q_transition_MPa" smooth unique with linespoints pt 5 lw 2 dt 2 \
       title "contractancy–dilatancy transition"
