# errors.csv from runs.csv: each run in the one-factor sweeps it belongs to, with its relative
# errors against that sweep's reference (most spheres, slowest rate, smallest safety factor).
# usage: awk -F, -v base_spheres=N -v base_rate=R -v base_safety=S -f errors.awk runs.csv
function abs(x) { return x < 0 ? -x : x }
function rel(x, ref) { return ref == 0 ? "nan" : sprintf("%.6g", abs(x / ref - 1)) }
NR == 1 { next }
{
    n++; test[n] = $1; N[n] = $2 + 0; rate[n] = $3 + 0; safety[n] = $4 + 0; wall[n] = $5
    steps[n] = $6
    E[n] = $7; nu[n] = $8; q[n] = $9
    sweeps[n] = ""
    if (rate[n] == base_rate && safety[n] == base_safety) sweeps[n] = sweeps[n] " spheres"
    if (N[n] == base_spheres && safety[n] == base_safety) sweeps[n] = sweeps[n] " strain_rate"
    if (N[n] == base_spheres && rate[n] == base_rate) sweeps[n] = sweeps[n] " time_step_safety"
}
function value(i, sweep) {
    return sweep == "spheres" ? N[i] : sweep == "strain_rate" ? rate[i] : safety[i]
}
function better(i, j, sweep) { # run i more accurate than run j in this sweep
    return sweep == "spheres" ? N[i] > N[j] : value(i, sweep) < value(j, sweep)
}
END {
    print "sweep,value,test,spheres,steps,wall_time_s,young_modulus_GPa,poisson_ratio," \
          "q_peak_MPa,error_young,error_poisson,error_q_peak,reference"
    split("spheres strain_rate time_step_safety", order, " ")
    for (k = 1; k <= 3; k++) {
        sweep = order[k]
        for (i = 1; i <= n; i++) {
            if (index(sweeps[i] " ", " " sweep " ") == 0) continue
            ref = i
            for (j = 1; j <= n; j++)
                if (test[j] == test[i] && index(sweeps[j] " ", " " sweep " ") && better(j, ref, sweep))
                    ref = j
            line[sweep, test[i], value(i, sweep)] = sprintf("%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s",
                sweep, value(i, sweep), test[i], N[i], steps[i], wall[i], E[i], nu[i], q[i],
                rel(E[i], E[ref]), rel(nu[i], nu[ref]), rel(q[i], q[ref]), ref == i ? "yes" : "no")
            keys[sweep, test[i]] = keys[sweep, test[i]] " " value(i, sweep)
            tests[test[i]] = 1
        }
    }
    # Sorted by sweep, test and value, so each sweep draws as one line.
    for (k = 1; k <= 3; k++)
        for (t in tests) {
            m = split(keys[order[k], t], v, " ")
            for (a = 1; a <= m; a++)
                for (b = a + 1; b <= m; b++)
                    if (v[b] + 0 < v[a] + 0) { x = v[a]; v[a] = v[b]; v[b] = x }
            for (a = 1; a <= m; a++) print line[order[k], t, v[a]]
        }
}
