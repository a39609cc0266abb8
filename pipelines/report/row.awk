# SPDX-License-Identifier: GPL-3.0-or-later
# One row of runs.csv from a run's dem-run report (JSON, one key per line) and its
# extract-curves summary (CSV): test,spheres,rate,safety,wall_time_s,steps,E,nu,q,limit_kind,turn.
# usage: awk -F, -v test=uc -v spheres=N -v rate=R -v safety=S -v turn=K -f row.awk report.json \
#            summary.csv
function number_of(line) { sub(/^[^:]*: */, "", line); sub(/,? *$/, "", line); return line }
FNR == 1 { file++ }
file == 1 {
    if ($0 ~ /"wall_time_s":/) wall = number_of($0)
    if ($0 ~ /"steps":/) steps = number_of($0)
    next
}
/^#/ { next }
!header { for (i = 1; i <= NF; i++) col[$i] = i; header = 1; next }
{
    printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", test, spheres, rate, safety, wall, steps,
           $col["young_modulus_GPa"], $col["poisson_ratio"], $col["q_limit_MPa"], $col["limit_kind"],
           turn
}
